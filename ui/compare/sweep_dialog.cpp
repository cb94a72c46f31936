#include "sweep_dialog.hpp"

#include "ui/status/number_format.hpp"
#include "batch_controls.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/sim/run_batch.hpp"
#include "core/io/settings.hpp"
#include "ui/files/file_dialogs.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"

namespace mpcui {

namespace {

// The table's result columns after the swept values.
const char* const kResultHeaders[] = {"collision", "min clearance [m]", "max error [m]", "final error [m]", "arrived",
                                      "contraction lost"};

QString settingText(const mpc::SettingRef& ref) {
  QString text = QString::fromStdString(mpc::settingPath(ref)) + QStringLiteral("  (") +
                 QString::fromStdString(ref.setting->label);
  if (!ref.setting->unit.empty()) text += QStringLiteral(", ") + QString::fromStdString(ref.setting->unit);
  return text + QLatin1Char(')');
}

}  // namespace

SweepDialog::SweepDialog(ScenarioDocument* document, QWidget* parent) : QDialog(parent), document_(document) {
  setWindowTitle(tr("Sweep"));
  setObjectName(QStringLiteral("sweepDialog"));
  auto* layout = new QVBoxLayout(this);
  auto* grid = new QGridLayout;
  grid->addWidget(new QLabel(tr("Setting"), this), 0, 1);
  grid->addWidget(new QLabel(tr("From"), this), 0, 2);
  grid->addWidget(new QLabel(tr("To"), this), 0, 3);
  grid->addWidget(new QLabel(tr("Values"), this), 0, 4);
  second_ = new QCheckBox(this);
  second_->setObjectName(QStringLiteral("sweepSecond"));
  second_->setToolTip(tr("Sweep a second setting: every combination of the two"));
  for (int a = 0; a < 2; ++a) {
    AxisRow& row = axes_[a];
    const QString n = QString::number(a + 1);
    row.setting = new QComboBox(this);
    row.setting->setObjectName(QStringLiteral("sweepSetting") + n);
    row.setting->setMinimumContentsLength(28);
    row.setting->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    row.from = new QDoubleSpinBox(this);
    row.to = new QDoubleSpinBox(this);
    for (QDoubleSpinBox* box : {row.from, row.to}) {
      box->setDecimals(4);
      box->setRange(-1e9, 1e9);
      box->setKeyboardTracking(false);
    }
    row.from->setObjectName(QStringLiteral("sweepFrom") + n);
    row.to->setObjectName(QStringLiteral("sweepTo") + n);
    row.count = new QSpinBox(this);
    row.count->setObjectName(QStringLiteral("sweepCount") + n);
    row.count->setRange(1, mpc::kMaxSweepCount);
    row.count->setValue(a == 0 ? 5 : 3);
    row.count->setToolTip(tr("Number of evenly spaced values, ends included"));
    if (a == 0) {
      grid->addWidget(new QLabel(tr("1"), this), 1, 0);
    } else {
      grid->addWidget(second_, 2, 0);
    }
    grid->addWidget(row.setting, a + 1, 1);
    grid->addWidget(row.from, a + 1, 2);
    grid->addWidget(row.to, a + 1, 3);
    grid->addWidget(row.count, a + 1, 4);
    connect(row.setting, qOverload<int>(&QComboBox::currentIndexChanged), this, [this, a] { settingChosen(a); });
  }
  grid->setColumnStretch(1, 1);
  layout->addLayout(grid);
  const auto enableSecond = [this](bool on) {
    for (QWidget* w : {static_cast<QWidget*>(axes_[1].setting), static_cast<QWidget*>(axes_[1].from),
                       static_cast<QWidget*>(axes_[1].to), static_cast<QWidget*>(axes_[1].count)})
      w->setEnabled(on && !running());
  };
  connect(second_, &QCheckBox::toggled, this, enableSecond);
  enableSecond(false);

  controls_ = std::make_unique<BatchControls>(this, QStringLiteral("sweep"),
                                              [this] { return static_cast<int>(done_.load()); });
  exportButton_ = new QPushButton(tr("&Export CSV\xE2\x80\xA6"), this);
  exportButton_->setObjectName(QStringLiteral("sweepExport"));
  exportButton_->setEnabled(false);
  controls_->row()->addWidget(exportButton_);
  layout->addLayout(controls_->row());

  status_ = new QLabel(tr("Flies every point of the grid on the open scenario, on every core (as mpc-sim --sweep); "
                          "the view and the editor stay usable meanwhile."),
                       this);
  status_->setObjectName(QStringLiteral("sweepStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(status_);

  table_ = new QTableWidget(this);
  table_->setObjectName(QStringLiteral("sweepTable"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumSize(620, 260);
  table_->verticalHeader()->setVisible(false);
  layout->addWidget(table_, 1);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &SweepDialog::reject);
  layout->addWidget(buttons);

  connect(controls_->runButton(), &QPushButton::clicked, this, &SweepDialog::run);
  connect(controls_->cancelButton(), &QPushButton::clicked, this, &SweepDialog::cancel);
  connect(exportButton_, &QPushButton::clicked, this, [this] {
    const QString path = askSavePath(this, tr("Export sweep"), suggestedSavePath(this, QStringLiteral("sweep"), QStringLiteral("csv")),
                                     tr("CSV (*.csv)"));
    if (!path.isEmpty()) exportCsv(path);
  });
  // The obstacles' settings depend on the open scenario.
  connect(document_, &ScenarioDocument::changed, this, &SweepDialog::fillSettings);
  fillSettings();
}

SweepDialog::~SweepDialog() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

void SweepDialog::fillSettings() {
  const mpc::Scenario& s = document_->scenario();
  for (int a = 0; a < 2; ++a) {
    QComboBox* box = axes_[a].setting;
    const QString current = box->currentData().toString();
    const QSignalBlocker block(box);
    box->clear();
    for (const mpc::SettingRef& ref : mpc::concreteSettings(s)) {
      if (ref.setting->kind != mpc::SettingKind::Number) continue;
      box->addItem(settingText(ref), QString::fromStdString(mpc::settingPath(ref)));
    }
    const int keep = box->findData(current);
    const int initial = box->findData(a == 0 ? QStringLiteral("position_mpc.k1") : QStringLiteral("attitude_mpc.alpha"));
    box->setCurrentIndex(keep >= 0 ? keep : std::max(0, initial));
    if (keep < 0) settingChosen(a);
  }
}

void SweepDialog::settingChosen(int axis) {
  // The slider's span of the setting: a sensible grid to start from.
  mpc::SettingRef ref;
  std::string error;
  const std::string path = axes_[axis].setting->currentData().toString().toStdString();
  if (!mpc::resolveSetting(document_->scenario(), path, &ref, &error)) return;
  axes_[axis].from->setValue(ref.setting->displayMin);
  axes_[axis].to->setValue(ref.setting->displayMax);
}

bool SweepDialog::setAxis(int axis, const QString& path, double from, double to, int count) {
  if (axis < 0 || axis > 1) return false;
  const int index = axes_[axis].setting->findData(path);
  if (index < 0) return false;
  axes_[axis].setting->setCurrentIndex(index);
  axes_[axis].from->setValue(from);
  axes_[axis].to->setValue(to);
  axes_[axis].count->setValue(count);
  if (axis == 1) second_->setChecked(true);
  return true;
}

void SweepDialog::setRunning(bool on) {
  controls_->setRunning(on);
  exportButton_->setEnabled(!on && !rows_.empty());
  for (int a = 0; a < 2; ++a) {
    const bool enabled = !on && (a == 0 || second_->isChecked());
    for (QWidget* w : {static_cast<QWidget*>(axes_[a].setting), static_cast<QWidget*>(axes_[a].from),
                       static_cast<QWidget*>(axes_[a].to), static_cast<QWidget*>(axes_[a].count)})
      w->setEnabled(enabled);
  }
  second_->setEnabled(!on);
}

void SweepDialog::run() {
  if (running()) return;
  std::vector<mpc::SweepAxis> axes;
  std::string error;
  for (int a = 0; a < (second_->isChecked() ? 2 : 1); ++a) {
    mpc::SweepAxis axis;
    if (!mpc::makeSweepAxis(axes_[a].setting->currentData().toString().toStdString(), axes_[a].from->value(),
                            axes_[a].to->value(), axes_[a].count->value(), &axis, &error)) {
      status_->setText(tr("Cannot sweep: %1").arg(QString::fromStdString(error)));
      return;
    }
    axes.push_back(std::move(axis));
  }
  std::vector<mpc::StudyPoint> points;
  if (!mpc::sweepPoints(document_->scenario(), axes, &points, &error)) {
    status_->setText(tr("Cannot sweep: %1").arg(QString::fromStdString(error)));
    return;
  }
  std::vector<mpc::RunRequest> requests;
  pendingValues_.clear();
  pendingColumns_.clear();
  for (const mpc::SweepAxis& a : axes) pendingColumns_.push_back(a.path);
  for (const mpc::StudyPoint& p : points) {
    requests.push_back({{}, p.scenario});
    pendingValues_.push_back(p.values);
  }
  cancel_ = false;
  done_ = 0;
  controls_->start(static_cast<int>(requests.size()));
  status_->setText(tr("Flying %n point(s)\xE2\x80\xA6", nullptr, static_cast<int>(requests.size())));
  setRunning(true);
  // The batch runner flies on every core; this thread waits for it and hands the runs (summaries
  // only) to the GUI thread through its event queue.
  thread_ = std::thread([this, requests = std::move(requests)] {
    std::vector<mpc::FinishedRun> runs =
        mpc::runBatch(requests, 0, &cancel_, /*keepRecords=*/false, [this](std::size_t n) { done_ = n; });
    const bool cancelled = runs.size() != requests.size();
    QMetaObject::invokeMethod(
        this, [this, cancelled, runs = std::move(runs)]() mutable { finish(cancelled, std::move(runs)); },
        Qt::QueuedConnection);
  });
}

void SweepDialog::cancel() {
  if (running()) cancel_ = true;
}

void SweepDialog::reject() {
  cancel();
  QDialog::reject();
}

void SweepDialog::finish(bool cancelled, std::vector<mpc::FinishedRun> runs) {
  if (thread_.joinable()) thread_.join();
  if (cancelled) {
    setRunning(false);
    status_->setText(tr("Cancelled after %1 of %2 points: the last finished sweep is kept.")
                         .arg(done_.load())
                         .arg(pendingValues_.size()));
    emit sweepCancelled();
    return;
  }
  rows_.clear();
  for (std::size_t i = 0; i < runs.size(); ++i) rows_.push_back({pendingValues_[i], runs[i].summary});
  columns_ = pendingColumns_;
  setRunning(false);
  controls_->progress()->setValue(static_cast<int>(runs.size()));
  int collisions = 0;
  for (const mpc::SummaryRow& r : rows_) collisions += r.summary.collision ? 1 : 0;
  status_->setText(tr("%n point(s) flown", nullptr, static_cast<int>(rows_.size())) + QStringLiteral("; ") +
                   tr("%n with a collision", nullptr, collisions) + QLatin1Char('.'));
  showTable();
  emit sweepFinished();
}

void SweepDialog::showTable() {
  table_->clear();
  const int labels = static_cast<int>(columns_.size());
  QStringList headers;
  for (const std::string& c : columns_) headers << QString::fromStdString(c);
  for (const char* h : kResultHeaders) headers << tr(h);
  table_->setColumnCount(headers.size());
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(rows_.size()));
  const auto put = [this](int row, int column, const QString& text, bool alarm = false) {
    auto* item = new QTableWidgetItem(text);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    if (alarm) item->setForeground(QColor(220, 40, 40));
    table_->setItem(row, column, item);
  };
  for (int r = 0; r < static_cast<int>(rows_.size()); ++r) {
    const mpc::SummaryRow& row = rows_[static_cast<std::size_t>(r)];
    for (int c = 0; c < labels; ++c) put(r, c, QString::fromStdString(row.labels[static_cast<std::size_t>(c)]));
    const mpc::RunSummary& s = row.summary;
    put(r, labels + 0, s.collision ? tr("YES") : tr("no"), s.collision);
    const double clearance = s.minClearance();
    // The colour follows the collision flag, the text the rounded number: "-0.000" was read as one.
    put(r, labels + 1, std::isfinite(clearance) ? fmt::fixed(clearance, fmt::kClearanceDecimals) : QStringLiteral("—"),
        s.collision);
    put(r, labels + 2, fmt::fixed(s.maxTrackingError, fmt::kClearanceDecimals));
    put(r, labels + 3, fmt::fixed(s.finalTrackingError, fmt::kClearanceDecimals));
    put(r, labels + 4, s.arrived ? tr("yes") : tr("NO"), !s.arrived);
    put(r, labels + 5, QStringLiteral("%1 / %2").arg(s.contractionViolations).arg(s.samples));
  }
  table_->resizeColumnsToContents();
}

bool SweepDialog::exportCsv(const QString& path) {
  if (rows_.empty()) {
    showError(this, tr("Nothing to export"), tr("No sweep has finished yet."));
    return false;
  }
  std::string error;
  if (!mpc::writeSummaryCsv(columns_, rows_, path.toStdString(), &error)) {
    showError(this, tr("Cannot export the sweep"), QString::fromStdString(error));
    return false;
  }
  status_->setText(tr("Wrote %n row(s) to %1", nullptr, static_cast<int>(rows_.size())).arg(QDir::toNativeSeparators(path)));
  return true;
}

}  // namespace mpcui
