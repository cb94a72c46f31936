#include "side_panel.hpp"

#include <cmath>
#include <limits>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QSlider>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "ui/display_frame.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/range_spin_box.hpp"

namespace mpcui {

namespace {
const char* const kAxes[] = {"x", "y", "z"};
constexpr double kDegrees = 180.0 / M_PI;
}  // namespace

SidePanel::SidePanel(ScenarioDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  for (QGroupBox* g : {buildAvoidance(), buildObstacle(), buildPosition(), buildAttitude(), buildReference(),
                       buildStructure()}) {
    // Groups keep their natural height; spare room goes to the stretch below, not into a
    // group whose fields were just hidden.
    g->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
    layout->addWidget(g);
  }
  layout->addStretch(1);

  connect(document_, &ScenarioDocument::scenarioReplaced, this, &SidePanel::refreshAll);
  connect(document_, &ScenarioDocument::obstaclesChanged, this, &SidePanel::refreshObstacle);
  connect(document_, &ScenarioDocument::selectionChanged, this, &SidePanel::refreshObstacle);
  connect(document_, &ScenarioDocument::structureChanged, this, &SidePanel::refreshStructure);
  connect(document_, &ScenarioDocument::historyApplied, this, &SidePanel::refreshAll);
  // A refused edit leaves the document as it was: show its values again, not the refused one.
  connect(document_, &ScenarioDocument::editRefused, this, &SidePanel::refreshAll);
  refreshAll();
}

ParamRow* SidePanel::row(const QString& name) const {
  for (ParamRow* r : rows_)
    if (r->objectName() == name) return r;
  return nullptr;
}

ParamRow* SidePanel::addRow(QWidget* group, const QString& name, const QString& label, const QString& unit,
                            double lo, double hi, int decimals, bool log, const QString& tip) {
  auto* r = new ParamRow(label, unit, lo, hi, decimals, log ? ParamRow::Scale::Log : ParamRow::Scale::Linear, tip,
                         group);
  r->setObjectName(name);
  // One undo step per slider gesture, however many values the drag went through.
  connect(r->slider(), &QSlider::sliderPressed, document_, &ScenarioDocument::beginGesture);
  connect(r->slider(), &QSlider::sliderReleased, document_, &ScenarioDocument::endGesture);
  connect(r, &ParamRow::refused, this, &SidePanel::message);
  group->layout()->addWidget(r);
  rows_.push_back(r);
  return r;
}

void SidePanel::editPosition(const std::function<void(mpc::PositionMpcParams&)>& edit) {
  mpc::PositionMpcParams p = document_->scenario().positionMpc;
  edit(p);
  document_->setPositionParams(p, editedName());
}

void SidePanel::editAttitude(const std::function<void(mpc::AttitudeMpcParams&)>& edit) {
  mpc::AttitudeMpcParams p = document_->scenario().attitudeMpc;
  edit(p);
  document_->setAttitudeParams(p, editedName());
}

void SidePanel::editObstacle(const std::function<void(mpc::Obstacle&)>& edit) {
  const int i = document_->selectedObstacle();
  if (i < 0) return;
  mpc::Obstacle o = document_->scenario().obstacles[static_cast<size_t>(i)];
  edit(o);
  document_->setObstacle(i, o, editedName());
}

QString SidePanel::editedName() const {
  // The rows' labels are rich text ("k<sub>1</sub>"); the undo menu shows plain text.
  const auto* r = qobject_cast<const ParamRow*>(sender());
  if (!r) return QString();
  return QString(r->label()->text()).remove(QRegularExpression(QStringLiteral("<[^>]*>")));
}

QGroupBox* SidePanel::buildAvoidance() {
  auto* g = new QGroupBox(tr("Obstacle avoidance"), this);
  auto* l = new QVBoxLayout(g);
  avoidance_ = new QComboBox(g);
  avoidance_->addItem(tr("None: track the path, ignore obstacles"), static_cast<int>(mpc::AvoidanceMode::None));
  avoidance_->addItem(tr("Penalty (eq. 22): soft, may enter"), static_cast<int>(mpc::AvoidanceMode::Penalty));
  avoidance_->addItem(tr("Constraints (eq. 23): hard"), static_cast<int>(mpc::AvoidanceMode::Constraints));
  avoidance_->setObjectName(QStringLiteral("avoidance"));
  avoidance_->setToolTip(tr("How the position MPC treats the detected obstacles. Applies at the next control period."));
  l->addWidget(avoidance_);
  connect(avoidance_, &QComboBox::currentIndexChanged, this, [this](int) {
    document_->setAvoidance(static_cast<mpc::AvoidanceMode>(avoidance_->currentData().toInt()));
  });

  unlimitedRange_ = new QCheckBox(tr("Every obstacle known from the start (infinite range)"), g);
  unlimitedRange_->setToolTip(tr("The paper's case. Untick to let the vehicle detect obstacles only within a range."));
  l->addWidget(unlimitedRange_);
  ParamRow* range = addRow(g, "detection_range", tr("Detection range"), "m", 0.1, 50.0, 2, true,
                           tr("Obstacles whose surface is farther than this from the vehicle are unknown to the "
                              "controller; they enter the problem online when detected."));
  connect(unlimitedRange_, &QCheckBox::toggled, this, [this, range](bool unlimited) {
    range->setEnabled(!unlimited);
    document_->setDetectionRange(unlimited ? std::numeric_limits<double>::infinity() : range->value());
  });
  connect(range, &ParamRow::valueEdited, this, [this](double v) {
    if (!unlimitedRange_->isChecked()) document_->setDetectionRange(v);
  });
  connect(addRow(g, "safety_margin", tr("Safety margin"), "m", 0.0, 0.5, 3, false,
                 tr("Added to every obstacle radius in constraint mode, to absorb the attitude loop's lag.")),
          &ParamRow::valueEdited, this, [this](double v) { editPosition([v](auto& p) { p.safetyMargin = v; }); });
  connect(addRow(g, "penalty_epsilon", tr("Penalty \xCE\xB5"), "", 0.0001, 1.0, 4, true,
                 tr("Singularity guard of the penalty term K / (\xCE\xB5 + \xE2\x80\x96\xCE\xBE \xE2\x88\x92 c\xE2\x80\x96\xC2\xB2_Q), eq. (22).")),
          &ParamRow::valueEdited, this, [this](double v) { editPosition([v](auto& p) { p.epsilon = v; }); });
  return g;
}

QGroupBox* SidePanel::buildReference() {
  auto* g = new QGroupBox(tr("Reference"), this);
  new QVBoxLayout(g);
  connect(addRow(g, "speed", tr("Speed"), "m/s", 0.05, 5.0, 2, true, tr("Speed along the reference polyline.")),
          &ParamRow::valueEdited, this, [this](double v) { document_->setReferenceSpeed(v); });
  connect(addRow(g, "yaw", tr("Yaw \xCF\x88<sub>d</sub>"), "\xC2\xB0", -180.0, 180.0, 1, false,
                 tr("Reference heading (rotation about z, which points down).")),
          &ParamRow::valueEdited, this, [this](double v) { document_->setReferenceYaw(v / kDegrees); });
  connect(addRow(g, "duration", tr("Duration"), "s", 1.0, 300.0, 1, true, tr("Length of the simulated run.")),
          &ParamRow::valueEdited, this, [this](double v) { document_->setDuration(v); });
  return g;
}

QGroupBox* SidePanel::buildPosition() {
  auto* g = new QGroupBox(tr("Position MPC (applies at the next period)"), this);
  new QVBoxLayout(g);
  connect(addRow(g, "k1", tr("k<sub>1</sub>"), "kg/s", 0.1, 50.0, 2, true, tr("Gain of the error state \xCE\xB4\xE2\x82\x81 = (m/k\xE2\x82\x81)\xCE\xB5\xE2\x82\x82 + \xCE\xB5\xE2\x82\x81, eq. (5).")),
          &ParamRow::valueEdited, this, [this](double v) { editPosition([v](auto& p) { p.k1 = v; }); });
  connect(addRow(g, "alpha1", tr("\xCE\xB1<sub>1</sub>"), "", 0.01, 0.99, 2, false,
                 tr("Contraction factor: L\xE2\x82\x81 at the period's end \xE2\x89\xA4 \xCE\xB1\xE2\x82\x81 L\xE2\x82\x81 at its start.")),
          &ParamRow::valueEdited, this, [this](double v) { editPosition([v](auto& p) { p.alpha = v; }); });
  for (int block = 0; block < 2; ++block) {
    for (int k = 0; k < 3; ++k) {
      const QString name = QStringLiteral("Q1_%1_%2").arg(block == 0 ? "eps" : "delta").arg(kAxes[k]);
      const QString label = QStringLiteral("Q<sub>1</sub> %1<sub>%2</sub>")
                                .arg(block == 0 ? QString::fromUtf8("\xCE\xB5") : QString::fromUtf8("\xCE\xB4"))
                                .arg(kAxes[k]);
      const int index = 3 * block + k;
      connect(addRow(g, name, label, "", 0.01, 100.0, 2, true,
                     tr("Diagonal entry of the state weight Q\xE2\x82\x81 on [\xCE\xB5\xE2\x82\x81; \xCE\xB4\xE2\x82\x81], eq. (9).")),
              &ParamRow::valueEdited, this, [this, index](double v) { editPosition([v, index](auto& p) { p.Q(index) = v; }); });
    }
  }
  for (int k = 0; k < 3; ++k) {
    connect(addRow(g, QStringLiteral("S1_%1").arg(kAxes[k]), QStringLiteral("S<sub>1</sub> %1").arg(kAxes[k]), "", 0.01,
                   100.0, 2, true, tr("Diagonal entry of the control weight S\xE2\x82\x81, eq. (9).")),
            &ParamRow::valueEdited, this, [this, k](double v) { editPosition([v, k](auto& p) { p.S(k) = v; }); });
  }
  return g;
}

QGroupBox* SidePanel::buildAttitude() {
  auto* g = new QGroupBox(tr("Attitude MPC (applies at the next period)"), this);
  new QVBoxLayout(g);
  connect(addRow(g, "lambda", tr("\xCE\xBB"), "", 0.01, 50.0, 2, true, tr("Weight \xCE\xBB of the attitude error, eq. (19).")),
          &ParamRow::valueEdited, this, [this](double v) { editAttitude([v](auto& p) { p.lambda = v; }); });
  connect(addRow(g, "alpha2", tr("\xCE\xB1<sub>2</sub>"), "", 0.01, 0.99, 2, false,
                 tr("Contraction factor of the attitude loop.")),
          &ParamRow::valueEdited, this, [this](double v) { editAttitude([v](auto& p) { p.alpha = v; }); });
  for (int k = 0; k < 3; ++k) {
    connect(addRow(g, QStringLiteral("Q2_%1").arg(kAxes[k]), QStringLiteral("Q<sub>2</sub> %1").arg(kAxes[k]), "", 0.01,
                   100.0, 2, true, tr("Diagonal entry of the angular-velocity-error weight Q\xE2\x82\x82.")),
            &ParamRow::valueEdited, this, [this, k](double v) { editAttitude([v, k](auto& p) { p.Q(k) = v; }); });
  }
  for (int k = 0; k < 3; ++k) {
    connect(addRow(g, QStringLiteral("S2_%1").arg(kAxes[k]), QStringLiteral("S<sub>2</sub> %1").arg(kAxes[k]), "", 0.01,
                   100.0, 2, true, tr("Diagonal entry of the torque weight S\xE2\x82\x82.")),
            &ParamRow::valueEdited, this, [this, k](double v) { editAttitude([v, k](auto& p) { p.S(k) = v; }); });
  }
  return g;
}

QGroupBox* SidePanel::buildObstacle() {
  obstacleGroup_ = new QGroupBox(tr("Selected obstacle"), this);
  auto* l = new QVBoxLayout(obstacleGroup_);
  obstacleTitle_ = new QLabel(obstacleGroup_);
  obstacleTitle_->setWordWrap(true);
  l->addWidget(obstacleTitle_);
  obstacleFields_ = new QWidget(obstacleGroup_);
  auto* fl = new QVBoxLayout(obstacleFields_);
  fl->setContentsMargins(0, 0, 0, 0);
  l->addWidget(obstacleFields_);
  for (int k = 0; k < 3; ++k) {
    const QString tip = k == 2 ? tr("Paper frame: z points down, so altitude = \xE2\x88\x92z. For a cylinder only x and y matter.")
                               : tr("Centre (sphere) or a point of the vertical axis (cylinder), paper frame.");
    // The field takes any legal position (a geofence far from the origin shows its real one),
    // the slider spans the neighbourhood of the paper's scene.
    ParamRow* row = addRow(obstacleFields_, QStringLiteral("obstacle_%1").arg(kAxes[k]), QStringLiteral("Centre %1").arg(kAxes[k]),
                           "m", -limits::kCoordinateMax, limits::kCoordinateMax, 2, false, tip);
    row->setSliderRange(-100.0, 100.0);
    connect(row, &ParamRow::valueEdited, this, [this, k](double v) { editObstacle([v, k](auto& o) { o.center(k) = v; }); });
  }
  connect(addRow(obstacleFields_, "obstacle_radius", tr("Radius"), "m", limits::kObstacleRadiusMin, limits::kObstacleRadiusMax,
                 2, true, tr("True radius of the obstacle.")),
          &ParamRow::valueEdited, this, [this](double v) { editObstacle([v](auto& o) { o.radius = v; }); });
  connect(addRow(obstacleFields_, "obstacle_K", tr("K<sub>i</sub>"), "", 0.01, 1000.0, 2, true,
                 tr("Penalty gain of this obstacle, eq. (22).")),
          &ParamRow::valueEdited, this, [this](double v) { editObstacle([v](auto& o) { o.penaltyK = v; }); });
  for (int k = 0; k < 3; ++k) {
    connect(addRow(obstacleFields_, QStringLiteral("obstacle_Q_%1").arg(kAxes[k]),
                   QStringLiteral("Q<sub>i</sub><sup>obs</sup> %1").arg(kAxes[k]), "", 0.0, 20.0, 2, false,
                   tr("Diagonal of the penalty metric Q_i of eq. (22); 0 ignores that axis.")),
            &ParamRow::valueEdited, this, [this, k](double v) { editObstacle([v, k](auto& o) { o.penaltyQ(k) = v; }); });
  }
  for (int k = 0; k < 3; ++k) {
    connect(addRow(obstacleFields_, QStringLiteral("obstacle_P_%1").arg(kAxes[k]),
                   QStringLiteral("P<sub>i</sub><sup>obs</sup> %1").arg(kAxes[k]), "", 0.0, 20.0, 2, false,
                   tr("Diagonal of the constraint metric P_i of eq. (23); a cylinder has P_z = 0.")),
            &ParamRow::valueEdited, this, [this, k](double v) { editObstacle([v, k](auto& o) { o.constraintP(k) = v; }); });
  }
  auto* remove = new QPushButton(tr("Delete obstacle"), obstacleFields_);
  remove->setToolTip(tr("Removes the selected obstacle (Delete key in the view)."));
  fl->addWidget(remove);
  connect(remove, &QPushButton::clicked, this, [this] {
    if (document_->selectedObstacle() >= 0) document_->removeObstacle(document_->selectedObstacle());
  });
  return obstacleGroup_;
}

QGroupBox* SidePanel::buildStructure() {
  auto* g = new QGroupBox(tr("Structure (changing it restarts the run)"), this);
  auto* form = new QFormLayout(g);
  auto spin = [this, g](const QString& field, double lo, double hi, int decimals, const QString& tip) {
    auto* s = new RangeSpinBox(field, g);
    connect(s, &RangeSpinBox::refused, this, &SidePanel::message);
    s->setRange(lo, hi);
    s->setDecimals(decimals);
    s->setSingleStep(decimals >= 2 ? 0.01 : 0.1);
    s->setSuffix(QStringLiteral(" s"));
    s->setKeyboardTracking(false);
    s->setToolTip(tip);
    return s;
  };
  sampleTime_ = spin(tr("Sample time"), 0.01, 1.0, 3, tr("Control period Ts of both MPCs."));
  sampleTime_->setObjectName(QStringLiteral("sample_time"));
  positionHorizon_ = spin(tr("Position horizon"), 0.1, 10.0, 2, tr("Prediction horizon Pp\xC2\xB7Ts of the position MPC (the paper: 3 s)."));
  positionHorizon_->setObjectName(QStringLiteral("position_horizon"));
  attitudeHorizon_ = spin(tr("Attitude horizon"), 0.05, 5.0, 2, tr("Prediction horizon Pr\xC2\xB7Ts of the attitude MPC (the paper: 1 s)."));
  attitudeHorizon_->setObjectName(QStringLiteral("attitude_horizon"));
  form->addRow(tr("Sample time T<sub>s</sub>"), sampleTime_);
  form->addRow(tr("P<sub>p</sub>\xC2\xB7T<sub>s</sub>"), positionHorizon_);
  form->addRow(tr("P<sub>r</sub>\xC2\xB7T<sub>s</sub>"), attitudeHorizon_);
  structureInfo_ = new QLabel(g);
  structureInfo_->setWordWrap(true);
  form->addRow(structureInfo_);
  applyStructure_ = new QPushButton(tr("Apply and restart"), g);
  applyStructure_->setToolTip(tr("These change the size of the optimisation problems: the simulation restarts at t = 0."));
  form->addRow(applyStructure_);
  auto pending = [this] {
    const mpc::Scenario& s = document_->scenario();
    const bool changed = sampleTime_->value() != s.sampleTime || positionHorizon_->value() != s.positionMpc.horizon ||
                         attitudeHorizon_->value() != s.attitudeMpc.horizon;
    applyStructure_->setEnabled(changed);
    const int pp = mpc::horizonSteps(positionHorizon_->value(), sampleTime_->value());
    const int pr = mpc::horizonSteps(attitudeHorizon_->value(), sampleTime_->value());
    structureInfo_->setText(tr("P<sub>p</sub> = %1, P<sub>r</sub> = %2 samples.%3")
                                .arg(pp)
                                .arg(pr)
                                .arg(changed ? tr(" <b>Not applied yet: needs a restart.</b>") : QString()));
  };
  for (QDoubleSpinBox* s : {sampleTime_, positionHorizon_, attitudeHorizon_})
    connect(s, &QDoubleSpinBox::valueChanged, this, pending);
  connect(applyStructure_, &QPushButton::clicked, this, [this] {
    // A refused combination has already said why (editRefused): claiming a restart would hide it.
    if (document_->setStructure(sampleTime_->value(), positionHorizon_->value(), attitudeHorizon_->value()))
      emit message(tr("Sample time and horizons applied: the simulation restarted at t = 0."));
  });
  connect(document_, &ScenarioDocument::structureChanged, this, pending);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, pending);
  return g;
}

void SidePanel::refreshStructure() {
  const mpc::Scenario& s = document_->scenario();
  const QSignalBlocker a(sampleTime_), b(positionHorizon_), c(attitudeHorizon_);
  sampleTime_->setValue(s.sampleTime);
  positionHorizon_->setValue(s.positionMpc.horizon);
  attitudeHorizon_->setValue(s.attitudeMpc.horizon);
  applyStructure_->setEnabled(false);
  structureInfo_->setText(tr("P<sub>p</sub> = %1, P<sub>r</sub> = %2 samples.")
                              .arg(mpc::horizonSteps(s.positionMpc.horizon, s.sampleTime))
                              .arg(mpc::horizonSteps(s.attitudeMpc.horizon, s.sampleTime)));
}

void SidePanel::refreshAll() {
  const mpc::Scenario& s = document_->scenario();
  {
    const QSignalBlocker block(avoidance_);
    avoidance_->setCurrentIndex(avoidance_->findData(static_cast<int>(s.avoidance)));
  }
  {
    const QSignalBlocker block(unlimitedRange_);
    unlimitedRange_->setChecked(!std::isfinite(s.detectionRange));
  }
  row("detection_range")->setEnabled(std::isfinite(s.detectionRange));
  row("detection_range")->setValue(std::isfinite(s.detectionRange) ? s.detectionRange : 3.0);
  row("safety_margin")->setValue(s.positionMpc.safetyMargin);
  row("penalty_epsilon")->setValue(s.positionMpc.epsilon);
  row("speed")->setValue(s.reference.speed);
  row("yaw")->setValue(s.reference.yaw * kDegrees);
  row("duration")->setValue(s.duration);
  row("k1")->setValue(s.positionMpc.k1);
  row("alpha1")->setValue(s.positionMpc.alpha);
  for (int k = 0; k < 3; ++k) {
    row(QStringLiteral("Q1_eps_%1").arg(kAxes[k]))->setValue(s.positionMpc.Q(k));
    row(QStringLiteral("Q1_delta_%1").arg(kAxes[k]))->setValue(s.positionMpc.Q(3 + k));
    row(QStringLiteral("S1_%1").arg(kAxes[k]))->setValue(s.positionMpc.S(k));
    row(QStringLiteral("Q2_%1").arg(kAxes[k]))->setValue(s.attitudeMpc.Q(k));
    row(QStringLiteral("S2_%1").arg(kAxes[k]))->setValue(s.attitudeMpc.S(k));
  }
  row("lambda")->setValue(s.attitudeMpc.lambda);
  row("alpha2")->setValue(s.attitudeMpc.alpha);
  refreshStructure();
  refreshObstacle();
}

void SidePanel::refreshObstacle() {
  const int i = document_->selectedObstacle();
  const auto& obstacles = document_->scenario().obstacles;
  if (i < 0 || i >= static_cast<int>(obstacles.size())) {
    obstacleTitle_->setText(tr("None selected. Click an obstacle in <i>Select / move</i>, or place one."));
    obstacleFields_->setVisible(false);
    return;
  }
  const mpc::Obstacle& o = obstacles[static_cast<size_t>(i)];
  obstacleTitle_->setText(tr("#%1 %2, altitude %3 m")
                              .arg(i + 1)
                              .arg(QString::fromLatin1(mpc::toString(o.shape)))
                              .arg(altitudeFromZ(o.center.z()), 0, 'f', 2));
  obstacleFields_->setVisible(true);
  for (int k = 0; k < 3; ++k) {
    row(QStringLiteral("obstacle_%1").arg(kAxes[k]))->setValue(o.center(k));
    row(QStringLiteral("obstacle_Q_%1").arg(kAxes[k]))->setValue(o.penaltyQ(k));
    row(QStringLiteral("obstacle_P_%1").arg(kAxes[k]))->setValue(o.constraintP(k));
  }
  row("obstacle_radius")->setValue(o.radius);
  row("obstacle_K")->setValue(o.penaltyK);
}

}  // namespace mpcui
