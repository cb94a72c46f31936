#pragma once
// What the scenario cannot keep, said while it is being set (issue 22): the reference runs into an
// obstacle faster than the controller can swerve round it in its detection range or horizon, or
// presses the vehicle against an inclusion fence (mpc::avoidanceWarnings, the same lines mpc-sim
// prints before it flies and the run summary keeps). A status-bar field in the warning colour,
// the first line shown, every line in its tooltip; hidden when there is nothing to say.
#include <QObject>
#include <QStringList>

class QStatusBar;
class QTimer;

namespace mpcui {

class FitLabel;
class ScenarioDocument;

class SetupWarnings : public QObject {
  Q_OBJECT

 public:
  SetupWarnings(ScenarioDocument* document, QStatusBar* bar);

  const QStringList& warnings() const { return warnings_; }
  FitLabel* label() const { return label_; }
  // "⚠ obstacles[0]: too fast to avoid (+1 more)": the first line's headline; empty without warnings.
  static QString fieldText(const QStringList& warnings);

 private:
  void refresh();

  ScenarioDocument* document_;
  FitLabel* label_ = nullptr;
  QTimer* debounce_ = nullptr;
  QStringList warnings_;
  QString meaning_;
};

}  // namespace mpcui
