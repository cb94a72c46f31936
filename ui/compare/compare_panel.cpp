#include "compare_panel.hpp"

#include "ui/status/number_format.hpp"

#include <cmath>

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ui/compare/run_library.hpp"

namespace mpcui {

namespace {
QIcon swatch(const QColor& colour) {
  QPixmap p(14, 14);
  p.fill(Qt::transparent);
  QPainter painter(&p);
  painter.fillRect(1, 1, 12, 12, colour);
  painter.setPen(colour.darker(160));
  painter.drawRect(1, 1, 11, 11);
  return QIcon(p);
}

QTableWidgetItem* cell(const QString& text, const QString& tip = QString()) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  if (!tip.isEmpty()) item->setToolTip(tip);
  return item;
}

QString metres(double v) { return fmt::fixed(v, fmt::kClearanceDecimals); }
}  // namespace

ComparePanel::ComparePanel(RunLibrary* library, QWidget* parent) : QWidget(parent), library_(library) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* buttons = new QHBoxLayout;
  auto button = [&](const char* name, const QString& text, const QString& tip) {
    auto* b = new QPushButton(text, this);
    b->setObjectName(QLatin1String(name));
    b->setToolTip(tip);
    buttons->addWidget(b);
    return b;
  };
  QPushButton* keep = button("keepRun", tr("Keep current run"),
                             tr("Add the run in the view (finished or not) to the comparison, with its settings"));
  QPushButton* modes = button("runModes", tr("Fly every mode"),
                              tr("Fly the current scenario to its end without avoidance, with penalty terms and with "
                                 "constraints, side by side"));
  QPushButton* fig2 = button("figure2", tr("Paper figure 2"),
                             tr("The paper's scenario with penalty terms (eq. 22): the sphere only, then both obstacles. "
                                "(The paper's path enters the sphere; with the exact integral of eq. 22 this one "
                                "clears it by 0.19 m, see the README.)"));
  QPushButton* fig3 = button("figure3", tr("Paper figure 3"),
                             tr("The paper's scenario with state constraints (eq. 23): the sphere only, then both obstacles"));
  buttons->addStretch(1);
  export_ = button("exportRuns", tr("Export CSV\u2026"), tr("Write the table, one row per kept run, as CSV"));
  remove_ = button("removeRun", tr("Remove"), tr("Remove the selected runs from the comparison"));
  clear_ = button("clearRuns", tr("Clear"), tr("Remove every kept run"));
  layout->addLayout(buttons);
  connect(keep, &QPushButton::clicked, this, &ComparePanel::keepCurrentRequested);
  connect(modes, &QPushButton::clicked, this, &ComparePanel::modesRequested);
  connect(fig2, &QPushButton::clicked, this, [this] { emit figureRequested(2); });
  connect(fig3, &QPushButton::clicked, this, [this] { emit figureRequested(3); });
  connect(remove_, &QPushButton::clicked, this, &ComparePanel::removeSelected);
  connect(export_, &QPushButton::clicked, this, &ComparePanel::exportRequested);
  connect(clear_, &QPushButton::clicked, library_, &RunLibrary::clear);

  progress_ = new QLabel(this);
  progress_->setObjectName(QStringLiteral("compareProgress"));
  progress_->hide();
  layout->addWidget(progress_);

  table_ = new QTableWidget(0, Columns, this);
  table_->setObjectName(QStringLiteral("compareTable"));
  // Two-line headers: the numbers' columns stay narrow and the run names get the width (issue 25:
  // "fig. 2, penalt…"); the tooltips say the whole.
  table_->setHorizontalHeaderLabels({tr("Run"), tr("Collision"), tr("Min\nclearance (m)"), tr("Max\ndeviation (m)"),
                                     tr("Final\nerror (m)"), tr("Contraction\nlost"), tr("Position solve\nmed / p99 (ms)"),
                                     tr("Attitude solve\nmed / p99 (ms)")});
  const QString tips[Columns] = {
      tr("Tick to show the run in the 3D view and the plots; double-click to rename"),
      tr("Whether the vehicle entered an obstacle"),
      tr("Smallest distance to any obstacle surface over the run (negative: inside)"),
      tr("Largest distance from the reference point"),
      tr("Distance from the reference point at the last sample"),
      tr("Samples at which a contraction constraint (eq. 10 or 20) was released"),
      tr("Median and 99th percentile of the position MPC's solve time"),
      tr("Median and 99th percentile of the attitude MPC's solve time")};
  for (int c = 0; c < Columns; ++c) table_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  for (int c = Run; c < Columns; ++c) table_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setTextElideMode(Qt::ElideRight);  // narrower than a name, the cell elides; its tooltip is whole
  layout->addWidget(table_, 1);

  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (refreshing_ || item->column() != Run) return;
    const int id = item->data(Qt::UserRole).toInt();
    const QString text = item->text();
    const bool visible = item->checkState() == Qt::Checked;
    const KeptRun* run = library_->find(id);
    if (!run) return;
    if (text.trimmed().isEmpty()) {
      // A run needs a name: the edit is refused and the old one shown again.
      const QSignalBlocker block(table_);
      item->setText(run->label);
    }
    // Either call may rebuild the table (and delete `item`): nothing reads it after them.
    library_->rename(id, text);
    library_->setVisible(id, visible);
  });
  connect(table_, &QTableWidget::itemSelectionChanged, this,
          [this] { remove_->setEnabled(!table_->selectionModel()->selectedRows().isEmpty()); });
  connect(library_, &RunLibrary::changed, this, &ComparePanel::refresh);
  refresh();
}

void ComparePanel::setProgress(const QString& text) {
  progress_->setText(text);
  progress_->setVisible(!text.isEmpty());
}

void ComparePanel::refresh() {
  refreshing_ = true;
  const QSignalBlocker block(table_);
  const auto& runs = library_->runs();
  table_->setRowCount(static_cast<int>(runs.size()));
  for (int row = 0; row < static_cast<int>(runs.size()); ++row) {
    const KeptRun& k = runs[static_cast<size_t>(row)];
    const mpc::RunSummary& s = k.run.summary;
    auto* name = new QTableWidgetItem(swatch(k.colour), k.label);
    name->setData(Qt::UserRole, k.id);
    name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable | Qt::ItemIsEditable);
    name->setCheckState(k.visible ? Qt::Checked : Qt::Unchecked);
    name->setToolTip(tr("%1\n%2 samples, avoidance %3")
                         .arg(k.label)
                         .arg(s.samples)
                         .arg(QLatin1String(mpc::toString(k.run.scenario.avoidance))));
    table_->setItem(row, Run, name);
    QTableWidgetItem* collision = cell(s.collision ? tr("YES") : tr("no"));
    if (s.collision) collision->setForeground(QColor(0xc0, 0x39, 0x2b));
    table_->setItem(row, Collision, collision);
    QString perObstacle;
    for (size_t i = 0; i < s.minClearancePerObstacle.size(); ++i)
      perObstacle += tr("obstacle %1: %2 m\n").arg(i + 1).arg(metres(s.minClearancePerObstacle[i]));
    table_->setItem(row, MinClearance, cell(metres(s.minClearance()), perObstacle.trimmed()));
    table_->setItem(row, MaxDeviation, cell(metres(s.maxTrackingError)));
    table_->setItem(row, FinalError, cell(metres(s.finalTrackingError)));
    table_->setItem(row, ContractionLost, cell(tr("%1 / %2").arg(s.contractionViolations).arg(s.samples)));
    table_->setItem(row, PositionSolve,
                    cell(QStringLiteral("%1 / %2").arg(fmt::fixed(s.positionSolveMedianMs, fmt::kSolveDecimals), fmt::fixed(s.positionSolveP99Ms, fmt::kSolveDecimals))));
    table_->setItem(row, AttitudeSolve,
                    cell(QStringLiteral("%1 / %2").arg(fmt::fixed(s.attitudeSolveMedianMs, fmt::kSolveDecimals), fmt::fixed(s.attitudeSolveP99Ms, fmt::kSolveDecimals))));
  }
  remove_->setEnabled(!table_->selectionModel()->selectedRows().isEmpty());
  clear_->setEnabled(!runs.empty());
  export_->setEnabled(!runs.empty());
  refreshing_ = false;
}

void ComparePanel::removeSelected() {
  std::vector<int> ids;
  for (const QModelIndex& index : table_->selectionModel()->selectedRows())
    ids.push_back(table_->item(index.row(), Run)->data(Qt::UserRole).toInt());
  for (int id : ids) library_->remove(id);
}

}  // namespace mpcui
