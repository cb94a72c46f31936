#include "monte_carlo_dialog.hpp"
#include "batch_controls.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QBarCategoryAxis>
#include <QBarSet>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStackedBarSeries>
#include <QValueAxis>
#include <QVBoxLayout>

#include "core/io/mission.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

namespace {

constexpr int kBins = 12;

// Whether realisations of `s` can differ: a drawn wind, noise or a drawn model-error sign.
bool randomWorld(const mpc::Scenario& s) {
  return s.environment.wind.turbulence != mpc::TurbulenceLevel::None || s.sensors.any() ||
         (s.modelError.any() && s.modelError.sign == mpc::ModelErrorSign::Random);
}

QString percent(double p) { return QString::number(100.0 * p, 'f', 1) + QStringLiteral(" %"); }
QString metres(double m) { return QString::asprintf("%+.3f", m); }

}  // namespace

MonteCarloDialog::MonteCarloDialog(ScenarioDocument* document, QWidget* parent, SceneView* view)
    : QDialog(parent), document_(document), view_(view) {
  setWindowTitle(tr("Monte Carlo"));
  setObjectName(QStringLiteral("monteCarloDialog"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  runs_ = new QSpinBox(this);
  runs_->setObjectName(QStringLiteral("monteCarloRuns"));
  runs_->setRange(1, 100000);
  runs_->setValue(200);
  runs_->setToolTip(tr("Realisations of the scenario's uncertain world (seeds S, S+1, ...)"));
  seed_ = new QSpinBox(this);
  seed_->setObjectName(QStringLiteral("monteCarloSeed"));
  seed_->setRange(0, 2147483647);
  seed_->setValue(static_cast<int>(std::min<std::uint64_t>(document_->scenario().environment.seedValue(), 2147483647)));
  seed_->setToolTip(tr("Seed of the first realisation; the same N and seed give the same study"));
  form->addRow(tr("Realisations N"), runs_);
  form->addRow(tr("First seed S"), seed_);
  showPaths_ = new QCheckBox(tr("Show paths in the view"), this);
  showPaths_->setObjectName(QStringLiteral("monteCarloShowPaths"));
  showPaths_->setChecked(true);
  showPaths_->setToolTip(tr("Draw every realisation's flown path in the 3D view, faint (red: entered an obstacle)"));
  showPaths_->setEnabled(view_ != nullptr);
  form->addRow(QString(), showPaths_);
  layout->addLayout(form);

  controls_ = std::make_unique<BatchControls>(this, QStringLiteral("monteCarlo"), [this] { return finishedRuns(); });
  layout->addLayout(controls_->row());

  result_ = new QLabel(tr("Flies N realisations of the open scenario on every core; the view and the editor "
                          "stay usable meanwhile."),
                       this);
  result_->setObjectName(QStringLiteral("monteCarloResult"));
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(result_);

  chart_ = new QChartView(new QChart, this);
  chart_->setObjectName(QStringLiteral("monteCarloHistogram"));
  chart_->setMinimumSize(520, 320);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->chart()->setTitle(tr("Minimum clearance of each run"));
  chart_->chart()->legend()->setAlignment(Qt::AlignBottom);
  layout->addWidget(chart_, 1);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &MonteCarloDialog::reject);
  layout->addWidget(buttons);

  connect(controls_->runButton(), &QPushButton::clicked, this, &MonteCarloDialog::run);
  connect(controls_->cancelButton(), &QPushButton::clicked, this, &MonteCarloDialog::cancel);
  connect(showPaths_, &QCheckBox::toggled, this, &MonteCarloDialog::showPaths);
  // The view drops its envelope on any change (SceneView); the dialog drops its copy too, so that
  // the checkbox cannot bring back the paths of a scenario that is no longer the open one.
  connect(document_, &ScenarioDocument::changed, this, [this] {
    paths_.clear();
    if (running()) edited_ = true;
  });
}

MonteCarloDialog::~MonteCarloDialog() {
  cancel_ = true;
  join();
}

void MonteCarloDialog::setRealisations(int n) { runs_->setValue(n); }
void MonteCarloDialog::setSeed(std::uint64_t seed) { seed_->setValue(static_cast<int>(seed)); }

void MonteCarloDialog::join() {
  if (thread_.joinable()) thread_.join();
}

void MonteCarloDialog::setRunning(bool on) {
  controls_->setRunning(on);
  runs_->setEnabled(!on);
  seed_->setEnabled(!on);
}

void MonteCarloDialog::run() {
  if (running()) return;
  const mpc::Scenario scenario = document_->scenario();
  randomWorld_ = randomWorld(scenario);
  total_ = runs_->value();
  const auto seed = static_cast<std::uint64_t>(seed_->value());
  std::vector<mpc::RunRequest> requests;
  for (const mpc::StudyRun& r : mpc::monteCarloRuns({mpc::StudyPoint{{}, scenario}}, total_, seed))
    requests.push_back(r.request);
  cancel_ = false;
  done_ = 0;
  edited_ = false;
  paths_.clear();
  showPaths();  // a new study clears the last one's envelope
  controls_->start(total_);
  result_->setText(tr("Flying %1 realisations (seeds %2 to %3)\xE2\x80\xA6").arg(total_).arg(seed).arg(seed + total_ - 1));
  setRunning(true);
  // The batch runner flies on every core; this thread only waits for it and hands the summaries
  // to the GUI thread through its event queue (no state shared but the two atomics).
  thread_ = std::thread([this, requests = std::move(requests)] {
    // Each worker writes only its own run's slot of the pre-sized `paths` (runBatch calls eachRun
    // concurrently for distinct indices), after the run, outside the solvers.
    std::vector<EnvelopePath> paths(requests.size());
    const auto keepPath = [&paths](std::size_t i, const std::vector<mpc::SampleRecord>& records) {
      std::vector<mpc::Vec3> flown;
      flown.reserve(records.size());
      for (const mpc::SampleRecord& r : records) flown.push_back(r.state.position);
      paths[i].points = mpc::decimatePath(flown, kEnvelopeTolerance);
    };
    const std::vector<mpc::FinishedRun> runs = mpc::runBatch(
        requests, 0, &cancel_, /*keepRecords=*/false, [this](std::size_t n) { done_ = n; }, keepPath);
    Outcome outcome;
    outcome.cancelled = runs.size() != requests.size();
    for (const mpc::FinishedRun& r : runs) outcome.summaries.push_back(r.summary);
    if (!outcome.cancelled) {
      for (std::size_t i = 0; i < paths.size(); ++i) paths[i].collided = runs[i].summary.collision;
      outcome.paths = std::move(paths);
    }
    QMetaObject::invokeMethod(this, [this, outcome = std::move(outcome)] { finish(outcome); }, Qt::QueuedConnection);
  });
}

void MonteCarloDialog::cancel() {
  if (running()) cancel_ = true;
}

void MonteCarloDialog::reject() {
  cancel();
  QDialog::reject();
}

void MonteCarloDialog::finish(const Outcome& outcome) {
  join();
  setRunning(false);
  if (outcome.cancelled) {
    controls_->progress()->setValue(finishedRuns());
    result_->setText(tr("Cancelled after %1 of %2 runs: nothing to report (a partial study would understate the "
                        "spread).")
                         .arg(finishedRuns())
                         .arg(total_));
    emit studyCancelled();
    return;
  }
  controls_->progress()->setValue(total_);
  stats_ = mpc::monteCarloStats(outcome.summaries);
  clearances_.clear();
  for (const mpc::RunSummary& s : outcome.summaries) clearances_.push_back(s.minClearance());
  if (!edited_) paths_ = outcome.paths;
  result_->setText(resultText());
  showHistogram();
  showPaths();
  emit studyFinished();
}

void MonteCarloDialog::showPaths() {
  if (!view_) return;
  view_->setEnvelope(showPaths_->isChecked() ? paths_ : std::vector<EnvelopePath>{});
}

QString MonteCarloDialog::resultText() const {
  const mpc::Proportion& p = stats_.collision;
  QString text = tr("<b>P(collision) = %1</b> (%2 of %3 runs), 95 % Wilson interval [%4, %5].<br>"
                    "Minimum clearance p1 / p5 / p50: %6 / %7 / %8 m. Final error p50 / p95: %9 / %10 m.<br>"
                    "Contraction released in %11 runs; actuators saturated in %12 runs.")
                     .arg(percent(p.estimate))
                     .arg(p.successes)
                     .arg(p.trials)
                     .arg(percent(p.low), percent(p.high))
                     .arg(metres(stats_.clearanceP1), metres(stats_.clearanceP5), metres(stats_.clearanceP50))
                     .arg(stats_.finalErrorP50, 0, 'f', 3)
                     .arg(stats_.finalErrorP95, 0, 'f', 3)
                     .arg(stats_.runsContractionNotHeld)
                     .arg(stats_.runsSaturated);
  if (!randomWorld_)
    text += tr("<br><i>This scenario draws nothing at random (no turbulence, sensor noise or random-sign model "
               "error): every realisation is the same flight. Set them in the Environment settings.</i>");
  if (edited_)
    text += tr("<br><i>The scenario changed while the study flew it: its paths are not drawn in the view.</i>");
  return text;
}

void MonteCarloDialog::showHistogram() {
  QChart* chart = chart_->chart();
  chart->removeAllSeries();
  for (QAbstractAxis* axis : chart->axes()) {
    chart->removeAxis(axis);
    delete axis;
  }
  std::vector<double> finite;
  for (double c : clearances_)
    if (std::isfinite(c)) finite.push_back(c);
  if (finite.empty()) return;  // no obstacles
  const auto [lo, hi] = std::minmax_element(finite.begin(), finite.end());
  // Bins of a round width (1, 2 or 5 times a power of ten) over the observed range.
  const double span = std::max(*hi - *lo, 1e-3);
  const double raw = span / kBins, power = std::pow(10.0, std::floor(std::log10(raw)));
  const double width = raw <= power ? power : raw <= 2 * power ? 2 * power : raw <= 5 * power ? 5 * power : 10 * power;
  const double start = std::floor(*lo / width) * width;
  const int bins = std::max(1, static_cast<int>(std::ceil((*hi - start) / width + 1e-9)));
  std::vector<int> entered(static_cast<size_t>(bins), 0), clear(static_cast<size_t>(bins), 0);
  for (double c : finite) {
    const int b = std::clamp(static_cast<int>((c - start) / width), 0, bins - 1);
    (c < 0.0 ? entered : clear)[static_cast<size_t>(b)]++;
  }
  auto* hit = new QBarSet(tr("entered an obstacle"));
  hit->setColor(QColor(220, 60, 50));
  auto* safe = new QBarSet(tr("stayed clear"));
  safe->setColor(QColor(70, 130, 200));
  QStringList labels;
  int most = 0;
  for (int b = 0; b < bins; ++b) {
    *hit << entered[static_cast<size_t>(b)];
    *safe << clear[static_cast<size_t>(b)];
    most = std::max(most, entered[static_cast<size_t>(b)] + clear[static_cast<size_t>(b)]);
    labels << QString::number(start + (b + 0.5) * width, 'f', width < 0.01 ? 3 : 2);
  }
  auto* series = new QStackedBarSeries;
  series->setBarWidth(0.95);
  series->append(hit);
  series->append(safe);
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  x->append(labels);
  x->setTitleText(tr("minimum clearance, bin centre (m)"));
  x->setLabelsAngle(-90);
  auto* y = new QValueAxis;
  // Whole runs on the axis: ticks every 1, 2, 5, 10, ... runs, about five of them.
  int step = 1;
  while (most / step > 5) step = step == 1 ? 2 : step == 2 ? 5 : step * 2;
  y->setTickType(QValueAxis::TicksDynamic);
  y->setTickAnchor(0);
  y->setTickInterval(step);
  y->setRange(0, (most + step - 1) / step * step);
  y->setLabelFormat(QStringLiteral("%d"));
  y->setTitleText(tr("runs"));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
}

}  // namespace mpcui
