#pragma once
// The mission table (View ▸ Mission Table): the waypoints, the obstacles and the inclusion fences
// as rows, side by side,
// over MissionTableModel, with Duplicate / Delete of the selected rows (each one undo step) and a
// footer with the mission's length and arrival time (MissionStatus::missionText).
//
// Selection is shared with the 3D view through the document: the current row of a table is the
// document's selected waypoint or obstacle (what the view highlights and drags), and a selection
// made in the view selects its row. A table may hold more rows selected than the document's one
// item (Ctrl / Shift + click): Duplicate and Delete act on all of them. One kind at a time, as
// in the document: selecting obstacles clears the waypoint rows.
#include <QStyledItemDelegate>
#include <QWidget>

#include <vector>

class QLabel;
class QPushButton;
class QTableView;

namespace mpcui {

class MissionTableModel;
class ScenarioDocument;

// Cell editors built from the column's setting: a field that refuses a number outside the legal
// range as the side panel's fields do (RangeSpinBox, naming the field), a shape box, or an
// "x, y, z" line for a vector.
class MissionTableDelegate : public QStyledItemDelegate {
  Q_OBJECT

 public:
  using QStyledItemDelegate::QStyledItemDelegate;
  QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const override;
  void setEditorData(QWidget* editor, const QModelIndex& index) const override;
  void setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const override;

 signals:
  void refused(const QString& message) const;
};

class MissionTable : public QWidget {
  Q_OBJECT

 public:
  explicit MissionTable(ScenarioDocument* document, QWidget* parent = nullptr);

  QTableView* waypointTable() const { return waypoints_; }
  QTableView* obstacleTable() const { return obstacles_; }
  QTableView* fenceTable() const { return fences_; }
  MissionTableModel* fenceModel() const { return fenceModel_; }
  MissionTableModel* waypointModel() const { return waypointModel_; }
  MissionTableModel* obstacleModel() const { return obstacleModel_; }
  QLabel* footer() const { return footer_; }
  QPushButton* duplicateButton() const { return duplicate_; }
  QPushButton* deleteButton() const { return delete_; }

  // The selected rows of the table holding a selection (sorted), and which table that is.
  std::vector<int> selectedRows(QTableView* table) const;
  // Duplicates / deletes the selected rows, one undo step; the copies come selected.
  void duplicateSelected();
  void deleteSelected();

 signals:
  // For the status bar: a refused edit or deletion, what Duplicate and Delete did.
  void message(const QString& text);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QTableView* makeTable(MissionTableModel* model);
  QTableView* activeTable() const;  // the one with selected rows, else nullptr
  // The active table, or nullptr after telling the operator to select rows to `verb`.
  QTableView* tableToActOn(const QString& verb);
  void selectRows(QTableView* table, const std::vector<int>& rows);
  void tableSelectionChanged(QTableView* table);
  void documentSelectionChanged();
  void refreshFooter();
  void refreshButtons();

  ScenarioDocument* document_;
  MissionTableModel* waypointModel_ = nullptr;
  MissionTableModel* obstacleModel_ = nullptr;
  MissionTableModel* fenceModel_ = nullptr;
  QTableView* waypoints_ = nullptr;
  QTableView* obstacles_ = nullptr;
  QTableView* fences_ = nullptr;  // read-only rows; Delete removes them (one undo step)
  QLabel* footer_ = nullptr;
  QPushButton* duplicate_ = nullptr;
  QPushButton* delete_ = nullptr;
  bool syncing_ = false;  // selecting rows from the document: not an operator's selection
};

}  // namespace mpcui
