#include "core/sim/simulation.hpp"

#include <chrono>
#include <cmath>

#include "core/control/attitude_mpc.hpp"
#include "core/control/position_mpc.hpp"
#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"

namespace mpc {
namespace {

// Plant integration steps per control period: 10 ms with the paper's Ts, well below it.
constexpr int kPlantSubsteps = 10;

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool sameObstacle(const Obstacle& a, const Obstacle& b) {
  return a.shape == b.shape && a.center == b.center && a.radius == b.radius && a.velocity == b.velocity &&
         a.size == b.size && a.yaw == b.yaw && a.vertices == b.vertices && a.bottom == b.bottom && a.top == b.top;
}

bool anyStartsWith(const std::vector<std::string>& paths, const char* prefix) {
  for (const std::string& p : paths)
    if (p.rfind(prefix, 0) == 0) return true;
  return false;
}

}  // namespace

Simulation::Simulation(const Scenario& scenario) : scenario_(scenario), reference_(scenario.reference) {
  rebuildControllers();
  reset();
}

Simulation::~Simulation() = default;

void Simulation::rebuildControllers() {
  // Model error reaches the controllers only; the plant integrates scenario_.vehicle.
  Rng modelRng(scenario_.environment.seedValue(), RandomStream::ModelError);
  controllerVehicle_ = mpc::controllerVehicle(scenario_.vehicle, scenario_.modelError, modelRng);
  positionMpc_ = std::make_unique<PositionMpc>(controllerVehicle_, scenario_.positionMpc, scenario_.sampleTime);
  attitudeMpc_ = std::make_unique<AttitudeMpc>(controllerVehicle_, scenario_.attitudeMpc, scenario_.sampleTime);
  positionMpc_->setSolverOptions(positionOptions_);
  attitudeMpc_->setSolverOptions(attitudeOptions_);
  positionMpc_->setLagDecayRate(scenario_.attitudeMpc.lambda);
  positionMpc_->setWorld(worldLimits(scenario_));
}

void Simulation::setSolverOptions(const SolverOptions& position, const SolverOptions& attitude) {
  positionOptions_ = position;
  attitudeOptions_ = attitude;
  positionMpc_->setSolverOptions(position);
  attitudeMpc_->setSolverOptions(attitude);
}

void Simulation::reset() {
  time_ = 0.0;
  stepIndex_ = 0;
  state_ = VehicleState{};
  const ReferenceSample start = reference_.at(0.0);
  state_.position = start.position;
  if (reference_.startsMoving()) state_.velocity = start.velocity;
  records_.clear();
  records_.reserve(static_cast<size_t>(std::ceil(duration() / scenario_.sampleTime)) + 1);
  predictedPath_.clear();
  detected_.assign(scenario_.obstacles.size(), false);
  haveRdHistory_ = false;
  previousRd_ = Mat3::Identity();
  previousOmegaD_ = Vec3::Zero();
  previousThrust_ = 0.0;
  wallSeconds_ = 0.0;
  // The same seed gives the same wind and noise from every reset.
  const double airspeed = scenario_.environment.wind.mean.norm() + scenario_.reference.speed;
  wind_ = std::make_unique<WindField>(scenario_.environment.wind, airspeed, scenario_.sampleTime, scenario_.environment.seedValue());
  sensorRng_ = std::make_unique<Rng>(scenario_.environment.seedValue(), RandomStream::Sensors);
  moveObstacles();
  positionMpc_->reset();
  attitudeMpc_->reset();
}

double Simulation::duration() const {
  return scenario_.duration == kAutoDuration ? reference_.travelTime() + kSettlingTime : scenario_.duration;
}

bool Simulation::finished() const { return stepIndex_ >= static_cast<int>(std::lround(duration() / scenario_.sampleTime)); }

void Simulation::runToEnd() {
  while (!finished()) step();
}

void Simulation::moveObstacles() {
  obstacles_.resize(scenario_.obstacles.size());
  for (size_t i = 0; i < obstacles_.size(); ++i) obstacles_[i] = scenario_.obstacles[i].at(time_);
}

void Simulation::updateDetections() {
  // Range to the obstacle's surface where it is now; a detected obstacle stays in the
  // controller's map (with its velocity, for obstacle_motion "predicted").
  for (size_t i = 0; i < obstacles_.size(); ++i)
    if (!detected_[i] && obstacles_[i].signedDistance(state_.position) <= scenario_.detectionRange) detected_[i] = true;
}

const SampleRecord& Simulation::step() {
  const auto wallStart = std::chrono::steady_clock::now();
  const VehicleParams& believed = controllerVehicle_;
  const double Ts = scenario_.sampleTime;
  const double m = believed.mass;
  const double k1 = scenario_.positionMpc.k1;
  const ReferenceSample ref = reference_.at(time_);

  moveObstacles();
  updateDetections();
  std::vector<Obstacle> known;
  for (size_t i = 0; i < obstacles_.size(); ++i)
    if (detected_[i]) known.push_back(obstacles_[i]);

  SampleRecord rec;
  rec.t = time_;
  rec.state = state_;
  // The controllers see only the measurement; the record and the collision check keep the truth.
  const VehicleState measured = measureState(state_, scenario_.sensors, *sensorRng_);
  rec.measured = measured;
  rec.wind = wind_->next(time_);
  rec.referencePosition = ref.position;
  rec.detected = static_cast<int>(known.size());
  rec.minClearance = minSignedDistance(obstacles_, state_.position);
  if (anyMoves(obstacles_))
    for (const Obstacle& o : obstacles_) rec.obstacleCenters.push_back(o.center);

  // Position loop, eq. (5), (9)-(14).
  const Vec3 eps1 = measured.position - ref.position;
  const Vec3 eps2 = measured.velocity - ref.velocity;
  Vec6 X;
  X << eps1, (m / k1) * eps2 + eps1;
  // The attitude lag d = -(T/k1)(R - Rd) e3 of eq. (7) acting now: the thrust and Rd applied over
  // the last period against the measured attitude.
  Vec3 lag = Vec3::Zero();
  if (haveRdHistory_) lag = -(previousThrust_ / k1) * (measured.attitude - previousRd_) * Vec3::UnitZ();
  auto t0 = std::chrono::steady_clock::now();
  const PositionMpcResult pos = positionMpc_->solve(X, time_, reference_, known, scenario_.avoidance, lag);
  rec.positionSolveMs = millisecondsSince(t0);
  rec.u = pos.u;
  rec.L1 = pos.L1;
  rec.L1Bound = pos.L1Bound;
  rec.positionContractionOk = pos.contractionOk;
  rec.positionStatus = pos.status;
  rec.positionEvaluations = pos.evaluations;

  const ThrustCommand command = thrustCommand(believed, k1, pos.u, ref.acceleration, ref.yaw);
  if (command.fallback) rec.positionStatus = SolveStatus::Fallback;
  const Mat3& Rd = command.desiredAttitude;

  // Omega_d and its derivative by backward differences of the applied Rd: the attitude MPC holds
  // them over its horizon (docs/design.md, attitude MPC).
  Vec3 omegaD = Vec3::Zero(), omegaDotD = Vec3::Zero();
  if (haveRdHistory_) {
    omegaD = logSO3(previousRd_.transpose() * Rd) / Ts;
    omegaDotD = (omegaD - previousOmegaD_) / Ts;
  }
  previousRd_ = Rd;
  previousOmegaD_ = omegaD;
  haveRdHistory_ = true;

  // Attitude loop, eq. (15)-(21).
  t0 = std::chrono::steady_clock::now();
  const AttitudeMpcResult att = attitudeMpc_->solve(measured.attitude, measured.angularVelocity, Rd, omegaD, omegaDotD);
  rec.attitudeSolveMs = millisecondsSince(t0);
  rec.L2 = att.L2;
  rec.L2Bound = att.L2Bound;
  rec.attitudeContractionOk = att.contractionOk;
  rec.attitudeStatus = att.status;
  rec.attitudeEvaluations = att.evaluations;
  if (inputObserver_)
    inputObserver_(ControllerInputs{time_, X, known, lag, measured.attitude, Rd, measured.angularVelocity, omegaD, omegaDotD});
  rec.contractionRelease = pos.release != ContractionRelease::Held ? pos.release
                           : att.contractionOk                     ? ContractionRelease::Held
                                                                   : ContractionRelease::Attitude;
  const Vec3 inertiaOmegaD = believed.inertia.cwiseProduct(omegaD);
  Vec3 torque = att.gamma + omegaD.cross(inertiaOmegaD) + believed.inertia.cwiseProduct(omegaDotD);
  if (!torque.allFinite()) {
    torque.setZero();
    rec.attitudeStatus = SolveStatus::Fallback;
  }
  const ActuatorCommand applied = saturate(scenario_.vehicle, command.thrust, torque);
  rec.thrust = applied.thrust;
  previousThrust_ = applied.thrust;
  rec.torque = applied.torque;
  rec.thrustSaturated = applied.thrustSaturated;
  rec.torqueSaturated = applied.torqueSaturated;

  const auto& plan = positionMpc_->predictedPositions();
  predictedPath_.assign(plan.begin(), plan.end());

  state_ = integratePlant(scenario_.vehicle, state_, applied.thrust, applied.torque, Ts, kPlantSubsteps, rec.wind);
  ++stepIndex_;
  time_ = stepIndex_ * Ts;
  moveObstacles();  // obstacles() is where they are at time()
  records_.push_back(std::move(rec));
  wallSeconds_ += millisecondsSince(wallStart) / 1000.0;
  return records_.back();
}

const char* toString(ApplyResult::Outcome outcome) {
  switch (outcome) {
    case ApplyResult::Outcome::Unchanged: return "unchanged";
    case ApplyResult::Outcome::Live: return "live";
    case ApplyResult::Outcome::Restarted: return "restarted";
    case ApplyResult::Outcome::Refused: return "refused";
  }
  return "refused";
}

ApplyResult Simulation::applyScenario(const Scenario& next) {
  ApplyResult result;
  if (std::string invalid = validateScenario(next); !invalid.empty()) {
    result.outcome = ApplyResult::Outcome::Refused;
    result.error = std::move(invalid);
    return result;
  }
  result.changed = changedSettings(scenario_, next);
  // Data outside the settings description (an imported mission's holds, segment speeds, origin and
  // boundaries) never change the problems' structure: they apply live like the reference.
  if (scenario_.reference.holdTimes != next.reference.holdTimes) result.changed.push_back("reference.hold_times");
  if (scenario_.reference.segmentSpeeds != next.reference.segmentSpeeds)
    result.changed.push_back("reference.segment_speeds");
  if (result.changed.empty() && scenarioToJson(scenario_) != scenarioToJson(next))
    result.changed.push_back("mission data");
  if (result.changed.empty()) return result;
  if (needsRestart(scenario_, next)) {
    scenario_ = next;
    reference_ = PolylineReference(scenario_.reference);
    rebuildControllers();
    reset();
    result.outcome = ApplyResult::Outcome::Restarted;
    return result;
  }
  // Live: every setting not flagged Restart. The controllers keep their warm starts (setParams
  // resets one only when its problem size changes, which a live setting never does).
  replaceObstacles(next.obstacles);
  const bool reference = anyStartsWith(result.changed, "reference.");
  const bool position = anyStartsWith(result.changed, "position_mpc.");
  const bool attitude = anyStartsWith(result.changed, "attitude_mpc.");
  scenario_ = next;
  if (reference) reference_ = PolylineReference(scenario_.reference);
  if (position) positionMpc_->setParams(scenario_.positionMpc);
  if (attitude) attitudeMpc_->setParams(scenario_.attitudeMpc);
  if (attitude) positionMpc_->setLagDecayRate(scenario_.attitudeMpc.lambda);
  positionMpc_->setWorld(worldLimits(scenario_));
  result.outcome = ApplyResult::Outcome::Live;
  return result;
}

// An obstacle that did not move or change size stays detected; any other starts unknown.
void Simulation::replaceObstacles(const std::vector<Obstacle>& obstacles) {
  std::vector<bool> detected(obstacles.size(), false);
  for (size_t i = 0; i < obstacles.size() && i < scenario_.obstacles.size(); ++i)
    detected[i] = detected_[i] && sameObstacle(obstacles[i], scenario_.obstacles[i]);
  scenario_.obstacles = obstacles;
  detected_ = detected;
  moveObstacles();
}

void Simulation::setPositionParams(const PositionMpcParams& params) {
  scenario_.positionMpc = params;
  positionMpc_->setParams(params);
}

void Simulation::setAttitudeParams(const AttitudeMpcParams& params) {
  scenario_.attitudeMpc = params;
  attitudeMpc_->setParams(params);
  positionMpc_->setLagDecayRate(params.lambda);
}

}  // namespace mpc
