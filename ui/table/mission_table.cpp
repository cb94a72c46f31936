#include "mission_table.hpp"

#include <algorithm>
#include <memory>

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSplitter>
#include <QStyle>
#include <QTableView>
#include <QVBoxLayout>

#include "ui/model/scenario_document.hpp"
#include "ui/panels/range_spin_box.hpp"
#include "ui/panels/setting_field.hpp"
#include "ui/status/mission_status.hpp"
#include "ui/table/mission_table_model.hpp"

namespace mpcui {

namespace {

using Kind = MissionTableModel::Kind;

const MissionTableModel::Column& columnAt(const QModelIndex& index) {
  return static_cast<const MissionTableModel*>(index.model())->column(index.column());
}

bool isDuplicateKey(const QKeyEvent* key) { return key->keyCombination() == QKeyCombination(Qt::CTRL, Qt::Key_D); }
bool isDeleteKey(const QKeyEvent* key) {
  return key->modifiers() == Qt::NoModifier && (key->key() == Qt::Key_Delete || key->key() == Qt::Key_Backspace);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Cell editors

QWidget* MissionTableDelegate::createEditor(QWidget* parent, const QStyleOptionViewItem& option,
                                            const QModelIndex& index) const {
  const MissionTableModel::Column& c = columnAt(index);
  const auto* model = static_cast<const MissionTableModel*>(index.model());
  if (c.kind == Kind::Shape) {
    auto* box = new QComboBox(parent);
    for (std::size_t k = 0; k < c.setting->choices.size(); ++k)
      box->addItem(QString::fromStdString(c.setting->choices[k]), static_cast<int>(k));
    return box;
  }
  if (c.kind == Kind::Triple) {
    auto* line = new QLineEdit(parent);
    line->setToolTip(tr("Three numbers: x, y, z"));
    return line;
  }
  if (c.kind != Kind::Number && c.kind != Kind::Speed) return QStyledItemDelegate::createEditor(parent, option, index);
  // The side panel's field for the same setting: same range, decimals, unit and refusal.
  const mpc::Setting& s = *c.setting;
  const QString field = c.kind == Kind::Speed ? tr("Speed of segment #%1").arg(index.row() + 1)
                                              : tr("%1 of %2").arg(settingLabel(s), model->rowName(index.row()));
  auto* spin = new RangeSpinBox(field, parent);
  spin->setDecimals(s.decimals);  // first: the range is rounded to the decimals
  spin->setRange(fieldLow(s), fieldHigh(s));
  const std::string& unit = s.displayUnit.empty() ? s.unit : s.displayUnit;
  if (!unit.empty()) spin->setSuffix(QStringLiteral(" ") + QString::fromStdString(unit));
  spin->setButtonSymbols(QAbstractSpinBox::NoButtons);  // a cell is too narrow for arrows
  spin->setFrame(false);
  spin->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
  connect(spin, &RangeSpinBox::refused, this, &MissionTableDelegate::refused);
  return spin;
}

void MissionTableDelegate::setEditorData(QWidget* editor, const QModelIndex& index) const {
  const QVariant value = index.data(Qt::EditRole);
  if (auto* spin = qobject_cast<RangeSpinBox*>(editor)) {
    spin->setValue(value.toDouble());
    spin->selectAll();
  } else if (auto* box = qobject_cast<QComboBox*>(editor)) {
    box->setCurrentIndex(box->findData(value.toInt()));
  } else if (auto* line = qobject_cast<QLineEdit*>(editor)) {
    line->setText(value.toString());
    line->selectAll();
  } else {
    QStyledItemDelegate::setEditorData(editor, index);
  }
}

void MissionTableDelegate::setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const {
  if (auto* spin = qobject_cast<RangeSpinBox*>(editor)) {
    // A number outside the range was refused (RangeSpinBox::refused) and the field went back to
    // the value it had: writing that back is no edit.
    spin->interpretText();
    model->setData(index, spin->value());
  } else if (auto* box = qobject_cast<QComboBox*>(editor)) {
    model->setData(index, box->currentData());
  } else if (auto* line = qobject_cast<QLineEdit*>(editor)) {
    if (line->text() != index.data(Qt::EditRole).toString()) model->setData(index, line->text());
  } else {
    QStyledItemDelegate::setModelData(editor, model, index);
  }
}

// ---------------------------------------------------------------------------------------------
// The dock's content

MissionTable::MissionTable(ScenarioDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  setObjectName(QStringLiteral("missionTable"));
  waypointModel_ = new MissionTableModel(document_, MissionTableModel::List::Waypoints, this);
  obstacleModel_ = new MissionTableModel(document_, MissionTableModel::List::Obstacles, this);
  fenceModel_ = new MissionTableModel(document_, MissionTableModel::List::Fences, this);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->setSpacing(2);

  auto* buttons = new QHBoxLayout;
  duplicate_ = new QPushButton(tr("Duplicate"), this);
  duplicate_->setObjectName(QStringLiteral("duplicateRows"));
  duplicate_->setToolTip(tr("Copy the selected rows (Ctrl+D): a waypoint's copy goes halfway along the segment "
                            "after it, an obstacle's beside it, east"));
  delete_ = new QPushButton(tr("Delete"), this);
  delete_->setObjectName(QStringLiteral("deleteRows"));
  delete_->setToolTip(tr("Remove the selected rows (Delete)"));
  for (QPushButton* b : {duplicate_, delete_}) b->setFocusPolicy(Qt::TabFocus);  // the table keeps the keys
  auto* hint = new QLabel(tr("Double-click or type to edit \xC2\xB7 Ctrl/Shift+click selects several rows"), this);
  hint->setEnabled(false);
  buttons->addWidget(duplicate_);
  buttons->addWidget(delete_);
  buttons->addSpacing(12);
  buttons->addWidget(hint, 1);
  layout->addLayout(buttons);

  auto* splitter = new QSplitter(Qt::Horizontal, this);
  const auto titled = [splitter](const QString& title, QTableView* table) {
    auto* box = new QWidget(splitter);
    auto* l = new QVBoxLayout(box);
    l->setContentsMargins(0, 0, 0, 0);
    l->setSpacing(1);
    auto* label = new QLabel(QStringLiteral("<b>%1</b>").arg(title), box);
    l->addWidget(label);
    l->addWidget(table, 1);
    splitter->addWidget(box);
  };
  waypoints_ = makeTable(waypointModel_);
  waypoints_->setObjectName(QStringLiteral("waypointTable"));
  obstacles_ = makeTable(obstacleModel_);
  obstacles_->setObjectName(QStringLiteral("obstacleTable"));
  fences_ = makeTable(fenceModel_);
  fences_->setObjectName(QStringLiteral("fenceTable"));
  fences_->horizontalHeader()->setStretchLastSection(true);
  titled(tr("Waypoints"), waypoints_);
  titled(tr("Obstacles"), obstacles_);
  titled(tr("Inclusion fences"), fences_);
  // The waypoints' few columns and the fences' one at their width, the obstacles' many get the rest.
  splitter->setStretchFactor(0, 0);
  splitter->setStretchFactor(1, 1);
  splitter->setStretchFactor(2, 0);
  const int waypointWidth = waypoints_->horizontalHeader()->length() + 2 * waypoints_->frameWidth() +
                            waypoints_->style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 4;
  const int fenceWidth = fontMetrics().horizontalAdvance(QStringLiteral("# 4 corners, 100.00 \u00D7 100.00 m around 100.00, 100.00"));
  splitter->setSizes({waypointWidth, 4 * waypointWidth, fenceWidth});
  layout->addWidget(splitter, 1);

  footer_ = new QLabel(this);
  footer_->setObjectName(QStringLiteral("missionTableFooter"));
  footer_->setToolTip(tr("Length of the reference path and the time its reference reaches the last waypoint"));
  layout->addWidget(footer_);

  connect(duplicate_, &QPushButton::clicked, this, &MissionTable::duplicateSelected);
  connect(delete_, &QPushButton::clicked, this, &MissionTable::deleteSelected);
  connect(document_, &ScenarioDocument::selectionChanged, this, &MissionTable::documentSelectionChanged);
  connect(document_, &ScenarioDocument::changed, this, &MissionTable::refreshFooter);
  refreshFooter();
  refreshButtons();
}

QTableView* MissionTable::makeTable(MissionTableModel* model) {
  auto* table = new QTableView(this);
  table->setModel(model);
  auto* delegate = new MissionTableDelegate(table);
  table->setItemDelegate(delegate);
  connect(delegate, &MissionTableDelegate::refused, this, &MissionTable::message);
  connect(model, &MissionTableModel::refused, this, &MissionTable::message);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                         QAbstractItemView::AnyKeyPressed | QAbstractItemView::SelectedClicked);
  table->setAlternatingRowColors(true);
  table->verticalHeader()->hide();  // the "#" column numbers the rows as the view labels them
  table->verticalHeader()->setDefaultSectionSize(table->fontMetrics().height() + 6);
  table->horizontalHeader()->setStretchLastSection(false);
  table->horizontalHeader()->setDefaultAlignment(Qt::AlignCenter);
  table->horizontalHeader()->setHighlightSections(false);
  table->setWordWrap(false);
  table->installEventFilter(this);
  const auto fit = [table] { table->resizeColumnsToContents(); };
  fit();
  // Rows come and go (a reset): keep the rows the operator had selected that still exist.
  auto kept = std::make_shared<std::vector<int>>();
  connect(model, &QAbstractItemModel::modelAboutToBeReset, this, [this, table, kept] { *kept = selectedRows(table); });
  connect(model, &QAbstractItemModel::modelReset, this, [this, table, kept, fit] {
    fit();
    std::vector<int> rows;
    for (int r : *kept)
      if (r < table->model()->rowCount()) rows.push_back(r);
    selectRows(table, rows);
    documentSelectionChanged();
  });
  connect(table->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          [this, table] { tableSelectionChanged(table); });
  connect(table->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this, table] { tableSelectionChanged(table); });
  return table;
}

std::vector<int> MissionTable::selectedRows(QTableView* table) const {
  std::vector<int> rows;
  for (const QModelIndex& i : table->selectionModel()->selectedRows()) rows.push_back(i.row());
  std::sort(rows.begin(), rows.end());
  return rows;
}

QTableView* MissionTable::activeTable() const {
  for (QTableView* t : {waypoints_, obstacles_, fences_})
    if (t->selectionModel()->hasSelection()) return t;
  return nullptr;
}

void MissionTable::selectRows(QTableView* table, const std::vector<int>& rows) {
  const bool was = syncing_;
  syncing_ = true;
  QItemSelection selection;
  for (int r : rows) selection.select(table->model()->index(r, 0), table->model()->index(r, table->model()->columnCount() - 1));
  table->selectionModel()->select(selection, QItemSelectionModel::ClearAndSelect);
  if (!rows.empty())
    table->selectionModel()->setCurrentIndex(table->model()->index(rows.back(), std::max(table->currentIndex().column(), 0)),
                                             QItemSelectionModel::NoUpdate);
  syncing_ = was;
  refreshButtons();
}

void MissionTable::tableSelectionChanged(QTableView* table) {
  refreshButtons();
  if (syncing_) return;
  const std::vector<int> rows = selectedRows(table);
  for (QTableView* other : {waypoints_, obstacles_, fences_})
    if (other != table && !rows.empty() && other->selectionModel()->hasSelection()) selectRows(other, {});
  // The current row, if selected, is the item the view shows selected; else the last one.
  int row = -1;
  if (!rows.empty()) {
    const int current = table->currentIndex().row();
    row = std::binary_search(rows.begin(), rows.end(), current) ? current : rows.back();
  }
  const int selected = table == waypoints_ ? document_->selectedWaypoint()
                       : table == fences_  ? document_->selectedBoundary()
                                           : document_->selectedObstacle();
  syncing_ = true;
  if (row >= 0) {
    if (table == waypoints_)
      document_->selectWaypoint(row);
    else if (table == fences_)
      document_->selectBoundary(row);  // its corners in the view, to be dragged
    else
      document_->selectObstacle(row);
  } else if (selected >= 0) {
    document_->clearSelection();
  }
  syncing_ = false;
}

void MissionTable::documentSelectionChanged() {
  if (syncing_) return;
  const int w = document_->selectedWaypoint(), o = document_->selectedObstacle();
  // A row already among the selected ones keeps the others selected: the operator's set stays.
  const auto follow = [this](QTableView* table, int row) {
    if (row < 0) {
      if (table->selectionModel()->hasSelection()) selectRows(table, {});
      return;
    }
    const std::vector<int> rows = selectedRows(table);
    if (!std::binary_search(rows.begin(), rows.end(), row)) selectRows(table, {row});
    table->scrollTo(table->model()->index(row, 0));
  };
  follow(waypoints_, w);
  follow(obstacles_, o);
  follow(fences_, document_->selectedBoundary());
}

QTableView* MissionTable::tableToActOn(const QString& verb) {
  QTableView* table = activeTable();
  if (!table) emit message(tr("Select rows of the mission table to %1.").arg(verb));
  return table;
}

void MissionTable::duplicateSelected() {
  QTableView* table = tableToActOn(tr("duplicate"));
  if (!table) return;
  const std::vector<int> rows = selectedRows(table);
  const bool waypoints = table == waypoints_;
  if (table == fences_) {
    emit message(tr("Fences are not duplicated: draw another with Draw fence (7)."));
    return;
  }
  const std::vector<int> copies = waypoints ? document_->duplicateWaypoints(rows) : document_->duplicateObstacles(rows);
  if (copies.empty()) {
    if (waypoints) emit message(tr("Duplicate refused: a copy would make a segment shorter than %1 m.").arg(ScenarioDocument::kMinSegment));
    return;
  }
  selectRows(table, copies);
  tableSelectionChanged(table);
  emit message(tr("%n row(s) duplicated.", "", static_cast<int>(copies.size())));
}

void MissionTable::deleteSelected() {
  QTableView* table = tableToActOn(tr("delete"));
  if (!table) return;
  const std::vector<int> rows = selectedRows(table);
  const bool waypoints = table == waypoints_;
  if (table == fences_) {
    document_->beginGesture();  // all of them one undo step
    for (auto r = rows.rbegin(); r != rows.rend(); ++r) document_->removeBoundary(*r);
    document_->endGesture();
  } else if (waypoints ? !document_->removeWaypoints(rows) : !document_->removeObstacles(rows)) {
    if (waypoints) emit message(ScenarioDocument::tooFewWaypointsMessage());
    return;
  }
  selectRows(table, {});  // what stood in those rows is gone: nothing is selected in its place
  emit message(tr("%n row(s) deleted.", "", static_cast<int>(rows.size())));
}

bool MissionTable::eventFilter(QObject* watched, QEvent* event) {
  auto* table = qobject_cast<QTableView*>(watched);
  if (!table || (event->type() != QEvent::ShortcutOverride && event->type() != QEvent::KeyPress))
    return QWidget::eventFilter(watched, event);
  auto* key = static_cast<QKeyEvent*>(event);
  // An open editor has the focus and the keys: what reaches the table is meant for its rows.
  if (!(isDeleteKey(key) || isDuplicateKey(key)))
    return QWidget::eventFilter(watched, event);
  if (event->type() == QEvent::ShortcutOverride) {
    // The table's rows, not the window's Delete Selected (the document's one item).
    event->accept();
    return true;
  }
  if (isDuplicateKey(key))
    duplicateSelected();
  else
    deleteSelected();
  return true;
}

void MissionTable::refreshFooter() {
  const mpc::Scenario& s = document_->scenario();
  footer_->setText(tr("%1 \xC2\xB7 %2 waypoints \xC2\xB7 %3 obstacles \xC2\xB7 %4 fences")
                       .arg(MissionStatus::missionText(s))
                       .arg(s.reference.waypoints.size())
                       .arg(s.obstacles.size())
                       .arg(s.boundaries.size()));
}

void MissionTable::refreshButtons() {
  const bool any = activeTable() != nullptr;
  duplicate_->setEnabled(any);
  delete_->setEnabled(any);
}

}  // namespace mpcui
