#pragma once
// The comparison dock: buttons that fly studies (the paper's figures 2 and 3, every avoidance
// mode on the current scenario) or keep the current run, and a table of the kept runs' summary
// figures, each row in its run's colour with a box that shows or hides it in the view and plots.
#include <QWidget>

class QLabel;
class QPushButton;
class QTableWidget;

namespace mpcui {

class RunLibrary;

class ComparePanel : public QWidget {
  Q_OBJECT

 public:
  enum Column { Run, Collision, MinClearance, MaxDeviation, FinalError, ContractionLost, PositionSolve, AttitudeSolve, Columns };

  ComparePanel(RunLibrary* library, QWidget* parent = nullptr);

  QTableWidget* table() const { return table_; }
  // Shown while runs fly ("Flying 2 runs…"); empty hides it.
  void setProgress(const QString& text);

 signals:
  void keepCurrentRequested();
  void figureRequested(int figure);
  void modesRequested();
  void exportRequested();

 private:
  void refresh();
  void removeSelected();

  RunLibrary* library_;
  QTableWidget* table_ = nullptr;
  QLabel* progress_ = nullptr;
  QPushButton* remove_ = nullptr;
  QPushButton* clear_ = nullptr;
  QPushButton* export_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace mpcui
