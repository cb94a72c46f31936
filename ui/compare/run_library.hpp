#pragma once
// The runs an operator keeps to compare (model side of the comparison): each finished run with
// its summary, a colour of its own and whether it is shown. Runs of one scenario: a new or opened
// scenario empties it (MainWindow), edits of the settings do not (comparing them is the point).
#include <vector>

#include <QColor>
#include <QObject>
#include <QString>

#include "core/sim/run_batch.hpp"

namespace mpcui {

struct KeptRun {
  int id = 0;
  QString label;
  QColor colour;
  bool visible = true;
  mpc::FinishedRun run;
};

class RunLibrary : public QObject {
  Q_OBJECT

 public:
  // Enough for a study (three modes x a few settings); more curves than this are unreadable, and
  // each run holds its records in memory.
  static constexpr int kMaxRuns = 12;

  explicit RunLibrary(QObject* parent = nullptr);

  // Keeps `run`, dropping the oldest when full; returns the new run's id.
  int add(mpc::FinishedRun run, const QString& label);
  void remove(int id);
  void clear();
  void setVisible(int id, bool visible);
  void rename(int id, const QString& label);

  const std::vector<KeptRun>& runs() const { return runs_; }
  const KeptRun* find(int id) const;
  bool empty() const { return runs_.empty(); }

 signals:
  void changed();

 private:
  QColor freeColour() const;

  std::vector<KeptRun> runs_;
  int nextId_ = 1;
};

}  // namespace mpcui
