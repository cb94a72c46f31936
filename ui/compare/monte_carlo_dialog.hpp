#pragma once
// Compare > Monte Carlo...: N seeded realisations of the open scenario's uncertain world, flown
// off the GUI thread with the core's Monte Carlo code (monteCarloRuns, runBatch, monteCarloStats,
// the same as `mpc-sim --monte-carlo N --seed S`), with a progress bar and a Cancel that stops
// the runs between two control periods. The result is what the operator asks first: the collision
// probability with its 95 % Wilson interval, the minimum clearance's percentiles, and a histogram
// of each run's minimum clearance (collisions in red). With "Show paths in the view" on, the
// study's realisations are drawn in the 3D view as a faint envelope (envelope_layer.hpp): each
// run's true flown positions, decimated during the study (Ramer-Douglas-Peucker at kEnvelopeTolerance)
// so that N = 2000 runs hold a few hundred points each, not every sample. The envelope goes when a
// new study starts or the scenario changes (it flew the scenario as it was).
#include <atomic>
#include <memory>
#include <cstdint>
#include <thread>
#include <vector>

#include <QDialog>

#include "core/sim/monte_carlo.hpp"
#include "ui/view/envelope_layer.hpp"

class QChartView;
class QCheckBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace mpcui {

class BatchControls;
class ScenarioDocument;
class SceneView;

class MonteCarloDialog : public QDialog {
  Q_OBJECT

 public:
  // `view`, when given, shows the envelope of the last study.
  explicit MonteCarloDialog(ScenarioDocument* document, QWidget* parent = nullptr, SceneView* view = nullptr);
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
  // The last finished study's decimated paths, one per realisation in seed order; emptied when the
  // scenario changes (or when the study flew a scenario edited meanwhile).
  const std::vector<EnvelopePath>& paths() const { return paths_; }
  // Tolerance of the paths' decimation, m.
  static constexpr double kEnvelopeTolerance = 0.02;

 signals:
  void studyFinished();
  void studyCancelled();

 protected:
  void reject() override;  // closing the dialog cancels a running study

 private:
  struct Outcome {
    bool cancelled = false;
    std::vector<mpc::RunSummary> summaries;
    std::vector<EnvelopePath> paths;
  };
  void finish(const Outcome& outcome);
  void join();
  void showHistogram();
  void setRunning(bool on);
  void showPaths();

  ScenarioDocument* document_;
  SceneView* view_;
  QCheckBox* showPaths_ = nullptr;
  QSpinBox* runs_ = nullptr;
  QSpinBox* seed_ = nullptr;
  std::unique_ptr<BatchControls> controls_;
  QLabel* result_ = nullptr;
  QChartView* chart_ = nullptr;

  std::thread thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<std::size_t> done_{0};
  int total_ = 0;
  bool randomWorld_ = false;
  mpc::MonteCarloStats stats_;
  std::vector<double> clearances_;
  std::vector<EnvelopePath> paths_;
  bool edited_ = false;  // the scenario changed while the running study flew it
};

}  // namespace mpcui
