#pragma once
// Compare > Monte Carlo...: N seeded realisations of the open scenario's uncertain world, flown
// off the GUI thread with the core's Monte Carlo code (monteCarloRuns, runBatch, monteCarloStats,
// the same as `mpc-sim --monte-carlo N --seed S`), with a progress bar and a Cancel that stops
// the runs between two control periods. The result is what the operator asks first: the collision
// probability with its 95 % Wilson interval, the minimum clearance's percentiles, and a histogram
// of each run's minimum clearance (collisions in red).
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include <QDialog>

#include "core/monte_carlo.hpp"

class QChartView;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace mpcui {

class ScenarioDocument;

class MonteCarloDialog : public QDialog {
  Q_OBJECT

 public:
  explicit MonteCarloDialog(ScenarioDocument* document, QWidget* parent = nullptr);
  ~MonteCarloDialog() override;  // cancels and joins a running study

  void setRealisations(int n);
  void setSeed(std::uint64_t seed);
  // Starts a study of the document's scenario as it is now; ignored while one runs.
  void run();
  void cancel();
  bool running() const { return thread_.joinable(); }
  int finishedRuns() const { return static_cast<int>(done_.load()); }

  // The last finished study (valid once studyFinished was emitted).
  const mpc::MonteCarloStats& stats() const { return stats_; }
  const std::vector<double>& clearances() const { return clearances_; }
  QString resultText() const;

 signals:
  void studyFinished();
  void studyCancelled();

 protected:
  void reject() override;  // closing the dialog cancels a running study

 private:
  struct Outcome {
    bool cancelled = false;
    std::vector<mpc::RunSummary> summaries;
  };
  void finish(const Outcome& outcome);
  void join();
  void showHistogram();
  void setRunning(bool on);

  ScenarioDocument* document_;
  QSpinBox* runs_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QPushButton* runButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* result_ = nullptr;
  QChartView* chart_ = nullptr;
  QTimer* poll_ = nullptr;

  std::thread thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<std::size_t> done_{0};
  int total_ = 0;
  bool randomWorld_ = false;
  mpc::MonteCarloStats stats_;
  std::vector<double> clearances_;
};

}  // namespace mpcui
