#include "core/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iterator>

#include "core/control/attitude_lag.hpp"
#include "core/control/attitude_mpc.hpp"
#include "core/control/position_mpc.hpp"
#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"
#include "core/plant/estimator.hpp"
#include "core/sim/run_summary.hpp"

namespace mpc {
namespace {

// Plant integration steps per control period: 10 ms with the paper's Ts, well below it.
constexpr int kPlantSubsteps = 10;
// The step of tilt (rad) the attitude loop's lag is identified on: about what a third of the
// default input range asks of the default k1 (6 N of 78 N).
constexpr double kLagIdentificationTilt = 0.08;

// Solve times are the solving thread's CPU time: what a solve costs, the same on an idle machine
// and on one whose other processes (or the other runs of a study) take the cores in between; the
// wall clock there measures the scheduler too.
double threadCpuMilliseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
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

// In constraint mode the reference is held inside the inclusion fences, the margin plus
// kFenceHoldAllowance in: a waypoint beyond its own fence is flown to the fence and held there
// (the run's summary names it), not pressed against (docs/world-shapes.md, "Limits").
PolylineReference fencedReference(const Scenario& s) {
  PolylineReference reference(s.reference);
  if (s.avoidance != AvoidanceMode::Constraints || s.boundaries.empty()) return reference;
  std::vector<std::vector<Eigen::Vector2d>> fences;
  for (const Boundary& b : s.boundaries) fences.push_back(b.vertices);
  reference.holdInside(std::move(fences), s.positionMpc.safetyMargin + kFenceHoldAllowance);
  return reference;
}

}  // namespace

Simulation::Simulation(const Scenario& scenario) : scenario_(scenario), reference_(fencedReference(scenario)) {
  rebuildControllers();
  reset();
}

Simulation::~Simulation() = default;

void Simulation::rebuildControllers() {
  // Model error reaches the controllers only; the plant integrates scenario_.vehicle.
  Rng modelRng(scenario_.environment.seedValue(), RandomStream::ModelError);
  controllerVehicle_ = mpc::controllerVehicle(scenario_.vehicle, scenario_.modelError, modelRng);
  const AttitudeLagFit lag = identifiedAttitudeLag();
  positionMpc_ = std::make_unique<PositionMpc>(controllerVehicle_, scenario_.positionMpc, scenario_.sampleTime, lag.time,
                                               lag.periodShare);
  attitudeMpc_ = std::make_unique<AttitudeMpc>(controllerVehicle_, scenario_.attitudeMpc, scenario_.sampleTime);
  positionMpc_->setSolverOptions(positionOptions_);
  attitudeMpc_->setSolverOptions(attitudeOptions_);
  positionMpc_->setLagDecayRate(scenario_.attitudeMpc.lambda);
  setAttitudeOvershoot(lag);
  positionMpc_->setAttitudeTurn(attitudeTurnPerPeriod(controllerVehicle_, scenario_.attitudeMpc, scenario_.sampleTime));
  positionMpc_->setWorld(worldLimits(scenario_));
}

AttitudeLagFit Simulation::identifiedAttitudeLag() const {
  // Only the Filtered model uses it: one attitude solve (about 0.1 ms) at each change.
  if (scenario_.positionMpc.lagModel != LagModel::Filtered) return {};
  return fitAttitudeLag(controllerVehicle_, scenario_.attitudeMpc, scenario_.sampleTime, kLagIdentificationTilt);
}

void Simulation::setAttitudeOvershoot(const AttitudeLagFit& lag) {
  std::vector<double> period, sample;
  if (lag.periodShare > 0.0) {
    period.assign(std::begin(lag.periodOvershoot), std::end(lag.periodOvershoot));
    sample.assign(std::begin(lag.sampleOvershoot), std::end(lag.sampleOvershoot));
  }
  positionMpc_->setAttitudeOvershoot(std::move(period), std::move(sample));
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
  const ReferenceSample start = reference_.unfenced(0.0);  // where the mission starts, fence or not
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
  imu_ = std::make_unique<ImuModel>(scenario_.sensors, scenario_.sampleTime, scenario_.environment.seedValue());
  lastImu_ = ImuSample{};
  estimator_.reset();
  if (scenario_.estimator.kind == EstimatorKind::Kalman)
    estimator_ = std::make_unique<StateEstimator>(scenario_.estimator, scenario_.sensors, controllerVehicle_.mass,
                                                  controllerVehicle_.gravity, scenario_.sampleTime);
  const double fixRate = scenario_.sensors.fixRate;
  fixEvery_ = fixRate > 0.0 ? std::max(1, static_cast<int>(std::lround(1.0 / (fixRate * scenario_.sampleTime)))) : 1;
  fixes_.assign(static_cast<std::size_t>(fixDelaySamples(scenario_.sensors, scenario_.sampleTime)) + 1, PositionFix{});
  moveObstacles();
  positionMpc_->reset();
  attitudeMpc_->reset();
}

double Simulation::duration() const {
  return scenario_.duration == kAutoDuration ? reference_.travelTime() + kSettlingTime : scenario_.duration;
}

bool Simulation::finished() const {
  // A state gone non-finite ends the run there: every later sample would be NaN (run_summary.hpp).
  if (!records_.empty() && !nonFiniteProblem(records_.back()).empty()) return true;
  return stepIndex_ >= static_cast<int>(std::lround(duration() / scenario_.sampleTime));
}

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
  // The controllers see only the estimate (or the measurement); the record and the collision
  // check keep the truth.
  VehicleState sensed = measureState(state_, scenario_.sensors, *sensorRng_);
  sensed.angularVelocity += imu_->gyroBias();
  rec.measured = sensed;
  const VehicleState measured = controllerView(rec, sensed);
  addChanceMargins(rec, known);
  positionMpc_->setTieBreakShift(rec.margin);
  rec.wind = wind_->next(time_);
  rec.referencePosition = ref.position;
  rec.detected = static_cast<int>(known.size());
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
  double t0 = threadCpuMilliseconds();
  const Vec3 disturbance = (m / k1) * rec.disturbanceEstimate;
  const PositionMpcResult pos = positionMpc_->solve(X, time_, reference_, known, scenario_.avoidance, lag, disturbance);
  rec.positionSolveMs = threadCpuMilliseconds() - t0;
  rec.u = pos.u;
  rec.L1 = pos.L1;
  rec.L1Bound = pos.L1Bound;
  rec.positionContractionOk = pos.contractionOk;
  rec.positionStatus = pos.status;
  rec.positionEvaluations = pos.evaluations;
  rec.positionFastPath = pos.fastPath;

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
  t0 = threadCpuMilliseconds();
  const AttitudeMpcResult att = attitudeMpc_->solve(measured.attitude, measured.angularVelocity, Rd, omegaD, omegaDotD);
  rec.attitudeSolveMs = threadCpuMilliseconds() - t0;
  rec.L2 = att.L2;
  rec.L2Bound = att.L2Bound;
  rec.attitudeContractionOk = att.contractionOk;
  rec.attitudeStatus = att.status;
  rec.attitudeEvaluations = att.evaluations;
  if (inputObserver_)
    inputObserver_(ControllerInputs{time_, X, known, lag, measured.attitude, Rd, measured.angularVelocity, omegaD,
                                    omegaDotD, disturbance});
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

  rec.path.reserve(kPlantSubsteps + 1);
  rec.path.push_back(state_.position);
  state_ = integratePlant(scenario_.vehicle, state_, applied.thrust, applied.torque, Ts, kPlantSubsteps, rec.wind, &rec.path);
  // Clearance on the continuous path: the obstacles of the scenario from the period's start.
  rec.minClearance = minSignedDistanceAlong(scenario_.obstacles, FlownPath{rec.path.data(), kPlantSubsteps + 1, time_, Ts / kPlantSubsteps});
  lastImu_ = imu_->sample(scenario_.vehicle, rec.state, state_, applied.thrust, rec.wind);
  if (estimator_) estimator_->predict(applied.thrust, lastImu_);
  ++stepIndex_;
  time_ = stepIndex_ * Ts;
  moveObstacles();  // obstacles() is where they are at time()
  records_.push_back(std::move(rec));
  wallSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  return records_.back();
}

VehicleState Simulation::controllerView(SampleRecord& rec, const VehicleState& measured) {
  if (!estimator_) {
    rec.estimated = measured;
    const double p2 = std::pow(scenario_.sensors.positionSigma, 2), v2 = std::pow(scenario_.sensors.velocitySigma, 2);
    rec.estimateCovariance.diagonal() << p2, p2, p2, v2, v2, v2;
    return measured;
  }
  // The fix taken now goes into the ring; the one arriving was taken the fix delay ago (the
  // start's own measurement, at sample 0, is not fused twice).
  const long slots = static_cast<long>(fixes_.size());
  fixes_[static_cast<std::size_t>(stepIndex_ % slots)] = PositionFix{measured.position, measured.velocity};
  const long taken = stepIndex_ - (slots - 1);
  const PositionFix* fix = taken >= 1 && taken % fixEvery_ == 0 ? &fixes_[static_cast<std::size_t>(taken % slots)] : nullptr;
  if (stepIndex_ == 0) estimator_->start(measured);
  else estimator_->update(measured, fix, lastImu_, previousThrust_);
  rec.estimated = estimator_->estimate();
  if (scenario_.estimator.disturbance == DisturbanceEstimate::On) rec.disturbanceEstimate = estimator_->disturbance();
  rec.estimateCovariance = estimator_->positionVelocityCovariance();
  return rec.estimated;
}

void Simulation::addChanceMargins(SampleRecord& rec, std::vector<Obstacle>& known) const {
  const double risk = scenario_.positionMpc.collisionRisk;
  if (!(risk > 0.0 && risk < 1.0) || known.empty() || scenario_.avoidance != AvoidanceMode::Constraints) return;
  // The flight's risk split evenly over the known obstacles, each passage one event: the
  // estimate's error is correlated over far more samples than a passage lasts (docs/estimation.md).
  const double quantile = normalQuantile(1.0 - risk / static_cast<double>(known.size()));
  const Mat3 covariance = rec.estimateCovariance.topLeftCorner<3, 3>();
  for (Obstacle& o : known) {
    // The obstacle's normal at the estimate: the gradient of its P-metric distance.
    Vec3 normal = o.constraintP.cwiseProduct(rec.estimated.position - o.center);
    const double sigma2 = normal.norm() > 1e-9 ? normal.normalized().dot(covariance * normal.normalized())
                                               : covariance.diagonal().maxCoeff();
    const double margin = quantile * std::sqrt(std::max(0.0, sigma2));
    o.radius += margin;
    rec.margin = std::max(rec.margin, margin);
  }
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
  if (result.changed.empty() && !sameMissionData(scenario_, next)) result.changed.push_back("mission data");
  if (result.changed.empty()) return result;
  if (needsRestart(scenario_, next)) {
    scenario_ = next;
    reference_ = fencedReference(scenario_);
    rebuildControllers();
    reset();
    result.outcome = ApplyResult::Outcome::Restarted;
    return result;
  }
  // Live: every setting not flagged Restart. The controllers keep their warm starts (setParams
  // resets one only when its problem size changes, which a live setting never does).
  replaceObstacles(next.obstacles);
  const bool position = anyStartsWith(result.changed, "position_mpc.");
  const bool attitude = anyStartsWith(result.changed, "attitude_mpc.");
  scenario_ = next;
  // The fences, the avoidance mode and the margin hold the reference too: rebuilt on any change.
  reference_ = fencedReference(scenario_);
  if (position) positionMpc_->setParams(scenario_.positionMpc);
  if (attitude) attitudeMpc_->setParams(scenario_.attitudeMpc);
  if (attitude) positionMpc_->setLagDecayRate(scenario_.attitudeMpc.lambda);
  if (attitude || position) {
    const AttitudeLagFit lag = identifiedAttitudeLag();
    positionMpc_->setAttitudeLagTime(lag.time, lag.periodShare);
    setAttitudeOvershoot(lag);
  }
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

}  // namespace mpc
