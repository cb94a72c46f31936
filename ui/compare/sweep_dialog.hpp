#pragma once
// Compare > Sweep...: a grid over one or two numeric settings of the open scenario, flown off the
// GUI thread with the core's sweep (core/sim/sweep.hpp, runBatch: what `mpc-sim --sweep` flies), with
// a progress bar and a Cancel that stops the runs between two control periods. The result is a
// table with one row per point (the swept values, collision, minimum clearance, tracking errors,
// arrival, contraction lost) that exports as CSV with the columns of `mpc-sim --sweep --out`.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include <QDialog>

#include "core/sim/run_summary.hpp"
#include "core/sim/sweep.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace mpcui {

class BatchControls;
class ScenarioDocument;

class SweepDialog : public QDialog {
  Q_OBJECT

 public:
  explicit SweepDialog(ScenarioDocument* document, QWidget* parent = nullptr);
  ~SweepDialog() override;  // cancels and joins a running sweep

  // Axis 0 or 1 (1 also switches the second setting on): the setting's concrete path, its range
  // and the number of values. False when `path` names no numeric setting of the open scenario.
  bool setAxis(int axis, const QString& path, double from, double to, int count);
  // Starts the sweep of the document's scenario as it is now; ignored while one runs. A bad grid
  // (a value the file refuses) is reported in the dialog, nothing is flown.
  void run();
  void cancel();
  bool running() const { return thread_.joinable(); }
  // The last finished sweep: one row per point, first setting outermost.
  const std::vector<mpc::SummaryRow>& rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }
  QTableWidget* table() const { return table_; }
  bool exportCsv(const QString& path);

 signals:
  void sweepFinished();
  void sweepCancelled();

 protected:
  void reject() override;  // closing the dialog cancels a running sweep

 private:
  struct AxisRow {
    QComboBox* setting = nullptr;
    QDoubleSpinBox* from = nullptr;
    QDoubleSpinBox* to = nullptr;
    QSpinBox* count = nullptr;
  };
  void fillSettings();
  void settingChosen(int axis);
  void finish(bool cancelled, std::vector<mpc::FinishedRun> runs);
  void showTable();
  void setRunning(bool on);

  ScenarioDocument* document_;
  AxisRow axes_[2];
  QCheckBox* second_ = nullptr;
  std::unique_ptr<BatchControls> controls_;
  QPushButton* exportButton_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;

  std::thread thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<std::size_t> done_{0};
  std::vector<std::vector<std::string>> pendingValues_;  // the running sweep's point labels
  std::vector<std::string> pendingColumns_;
  std::vector<mpc::SummaryRow> rows_;
  std::vector<std::string> columns_;
};

}  // namespace mpcui
