#pragma once
// The row under a batch dialog's settings (Monte Carlo, sweep): a progress bar, Run and Cancel,
// and the poll that moves the bar while the batch flies on a background thread. The widgets are
// children of the dialog; the dialog connects Run and Cancel and adds its own buttons to row().
#include <functional>

#include <QString>

class QHBoxLayout;
class QProgressBar;
class QPushButton;
class QTimer;
class QWidget;

namespace mpcui {

class BatchControls {
 public:
  // Object names are `namePrefix` + Progress / Run / Cancel (the tests find them by name);
  // `finished` is read every 100 ms while running, from the GUI thread.
  BatchControls(QWidget* dialog, const QString& namePrefix, std::function<int()> finished);

  QHBoxLayout* row() const { return row_; }
  QProgressBar* progress() const { return progress_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* cancelButton() const { return cancel_; }

  // Run enabled when idle, Cancel while running; the poll runs while running.
  void setRunning(bool on);
  // A new batch of `total` items starts from zero.
  void start(int total);

 private:
  QHBoxLayout* row_;
  QProgressBar* progress_;
  QPushButton* run_;
  QPushButton* cancel_;
  QTimer* poll_;
};

}  // namespace mpcui
