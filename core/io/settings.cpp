#include "core/io/settings.hpp"

#include <QByteArray>
#include <QLocale>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include "core/io/scenario_io.hpp"
#include "core/io/settings_table.hpp"

namespace mpc {
namespace {

using namespace settings_table;

Obstacle& obstacle(Scenario& s, std::size_t i) { return s.obstacles[i]; }
const Obstacle& obstacle(const Scenario& s, std::size_t i) { return s.obstacles[i]; }

using G = SettingGroup;

// The table, in the order of the scenario file, one function per part of the file.
void vehicleAndReference(Table& t) {
  t.group(G::Vehicle, SettingApply::Restart);
  t.number("vehicle.mass", "Mass", "kg", kMass, {0.5, 50, 2, SettingScale::Log}, "Mass m of the vehicle.",
           [](auto& s, std::size_t) -> auto& { return s.vehicle.mass; });
  t.vector("vehicle.inertia", {"Inertia x", "Inertia y", "Inertia z"}, "kg m²", kInertia,
           {0.01, 5, 3, SettingScale::Log}, "Diagonal of the inertia matrix I, body axes.",
           [](auto& s, std::size_t) -> auto& { return s.vehicle.inertia; });
  t.advanced();
  t.number("vehicle.gravity", "Gravity", "m/s²", kGravity, {0, 20, 2, SettingScale::Linear},
           "Gravitational acceleration g, along +z (down).", [](auto& s, std::size_t) -> auto& { return s.vehicle.gravity; });
  t.group(SettingGroup::Vehicle, SettingApply::Live);  // the plant's own: no controller depends on them
  t.advanced();
  t.vector("vehicle.drag", {"Drag x", "Drag y", "Drag z"}, "N s/m", kDrag, {0, 2, 2, SettingScale::Linear},
           "Aerodynamic drag on the air-relative velocity, inertial axes; 0: the wind has no effect.",
           [](auto& s, std::size_t) -> auto& { return s.vehicle.drag; });
  t.number("vehicle.thrust_max", "Thrust limit", "N", kThrust, {10, 1000, 0, SettingScale::Log},
           "Largest thrust the plant produces; infinite (null in the file): unlimited.",
           [](auto& s, std::size_t) -> auto& { return s.vehicle.thrustMax; });
  t.vector("vehicle.torque_max", {"Torque limit x", "Torque limit y", "Torque limit z"}, "N m", kTorque,
           {0.1, 20, 2, SettingScale::Log}, "Largest torque magnitude the plant produces per axis; infinite: unlimited.",
           [](auto& s, std::size_t) -> auto& { return s.vehicle.torqueMax; });

  t.group(G::Reference);
  t.vector("reference.waypoints[i]", {"Waypoint x", "Waypoint y", "Waypoint z"}, "m", kCoordinate, kPosition,
           "Waypoint of the reference polyline, paper frame (z points down, altitude = -z).",
           [](auto& s, std::size_t i) -> auto& { return s.reference.waypoints[i]; });
  t.number("reference.speed", "Speed", "m/s", kFlightSpeed, {0.05, 5, 2, SettingScale::Log},
           "Speed along the reference polyline.", [](auto& s, std::size_t) -> auto& { return s.reference.speed; });
  Setting& yaw = t.number("reference.yaw", "Yaw ψd", "rad", kAny, {-kPi, kPi, 1, SettingScale::Linear},
                          "Reference heading (rotation about z, which points down).",
                          [](auto& s, std::size_t) -> auto& { return s.reference.yaw; });
  yaw.displayFactor = 180.0 / kPi;
  yaw.displayUnit = "°";
  t.choice("reference.profile", "Profile", kReferenceProfileNames,
           "Smooth: every segment flown from rest to rest under the acceleration limit; constant: the paper's "
           "constant speed from t = 0, with steps at the corners.",
           [](auto& s, std::size_t) -> auto& { return s.reference.profile; });
  t.number("reference.acceleration", "Acceleration", "m/s²", kAcceleration, {0.05, 5, 2, SettingScale::Log},
           "Largest acceleration of the smooth profile.",
           [](auto& s, std::size_t) -> auto& { return s.reference.acceleration; });
  t.advanced();
  t.choice("reference.start", "Start", kStartStateNames,
           "Where the vehicle starts: auto (at rest for the smooth profile, moving on the reference for the constant "
           "one), at rest, or moving at the reference's velocity (takes effect at the next start).",
           [](auto& s, std::size_t) -> auto& { return s.reference.start; });
}

void obstaclesAndRun(Table& t) {
  t.group(G::Obstacles);
  t.choice("obstacles[i].shape", "Shape",
           kObstacleShapeNames,
           "A sphere, a vertical cylinder (infinite unless it has a bottom or top), a box (a building), or a prism "
           "(a footprint between two altitudes).", [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).shape; })
      .load = [](Scenario& s, std::size_t i, double v) {
        // Read first (the weights that follow in the file override): the shape's own weights.
        Obstacle& o = obstacle(s, i);
        const ObstacleShape shape = kObstacleShapeNames.entries[static_cast<std::size_t>(v)].value;
        o = shape == ObstacleShape::Sphere     ? Obstacle::sphere(o.center, o.radius)
            : shape == ObstacleShape::Cylinder ? Obstacle::cylinder(o.center, o.radius)
            : shape == ObstacleShape::Box      ? Obstacle::box(o.center, o.size, o.yaw)
                                               : Obstacle::prism(o.vertices, o.bottom, o.top);
      };
  t.vector("obstacles[i].center", {"Centre x", "Centre y", "Centre z"}, "m", kCoordinate, kPosition,
           "Centre (sphere) or a point of the vertical axis (cylinder), paper frame; a cylinder ignores z.",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).center; });
  t.number("obstacles[i].radius", "Radius", "m", kRadius, {kMinObstacleRadius, 10, 2, SettingScale::Log},
           "True radius of the obstacle.", [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).radius; });
  t.vector("obstacles[i].velocity", {"Velocity x", "Velocity y", "Velocity z"}, "m/s", kSpeed,
           {-5, 5, 2, SettingScale::Linear}, "Constant velocity of the obstacle; its centre is where it is at t = 0.",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).velocity; });
  const std::size_t sizeFirst = t.size();
  t.vector("obstacles[i].size", {"Size x", "Size y", "Size z"}, "m", kLength, {0.1, 50, 2, SettingScale::Log},
           "A box's edge lengths along its own axes.", [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).size; });
  Setting& boxYaw = t.number("obstacles[i].yaw", "Yaw", "rad", kAny, {-kPi, kPi, 1, SettingScale::Linear},
                             "A box's heading: its x edge turned about z (down) by this from north.",
                             [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).yaw; });
  boxYaw.displayFactor = 180.0 / kPi;
  boxYaw.displayUnit = "°";
  t.number("obstacles[i].bottom", "Bottom", "m", kCoordinate, {0, 100, 1, SettingScale::Linear},
           "Altitude (−z) of a cylinder's or prism's lower end; absent: none (down forever).",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).bottom; });
  t.number("obstacles[i].top", "Top", "m", kCoordinate, {0, 100, 1, SettingScale::Linear},
           "Altitude (−z) of a cylinder's or prism's upper end; absent: none (up forever).",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).top; });
  // Each shape's own: a box's size and yaw, a cylinder's or prism's ends where it has them.
  for (std::size_t k = sizeFirst; k < t.size(); ++k) {
    const bool ends = t.at(k).path == "obstacles[i].bottom" || t.at(k).path == "obstacles[i].top";
    t.at(k).optional = ends;
    t.at(k).inItem = [ends](const Scenario& s, std::size_t i) {
      const ObstacleShape shape = s.obstacles[i].shape;
      return ends ? shape == ObstacleShape::Cylinder || shape == ObstacleShape::Prism : shape == ObstacleShape::Box;
    };
  }
  t.number("obstacles[i].penalty.K", "Kᵢ", "", kNonNegative, {0.01, 1000, 2, SettingScale::Log},
           "Penalty gain of this obstacle, eq. (22).", [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).penaltyK; });
  t.vector("obstacles[i].penalty.Q", {"Qᵢ x", "Qᵢ y", "Qᵢ z"}, "", kNonNegative, kMetric,
           "Diagonal of the penalty metric Qᵢ of eq. (22); 0 ignores that axis.",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).penaltyQ; });
  t.vector("obstacles[i].constraint.P", {"Pᵢ x", "Pᵢ y", "Pᵢ z"}, "", kNonNegative, kMetric,
           "Diagonal of the constraint metric Pᵢ of eq. (23); a cylinder has P z = 0.",
           [](auto& s, std::size_t i) -> auto& { return obstacle(s, i).constraintP; });
  t.choice("avoidance", "Avoidance",
           kAvoidanceModeNames,
           "How the position MPC treats the detected obstacles: ignore them, penalty (eq. 22) or constraints (eq. 23).",
           [](auto& s, std::size_t) -> auto& { return s.avoidance; });

  t.group(G::Run, SettingApply::Restart);
  t.number("sample_time", "Sample time Ts", "s", kSampleTime, {0.01, 1, 3, SettingScale::Log},
           "Control period Ts of both MPCs.", [](auto& s, std::size_t) -> auto& { return s.sampleTime; });
  t.group(G::Run);
  t.number("duration", "Duration", "s", kPositive, {1, 300, 1, SettingScale::Log},
           "Length of the simulated run; \"auto\" (0 here) is the reference's arrival time plus 5 s.",
           [](auto& s, std::size_t) -> auto& { return s.duration; })
      .autoValue = kAutoDuration;
  t.group(G::Obstacles);
  t.number("detection_range", "Detection range", "m", kPositiveOrInfinite, {0.1, 50, 2, SettingScale::Log},
           "Obstacles whose surface is farther than this from the vehicle are unknown to the controller; "
           "infinite (null in the file): all are known from the start.",
           [](auto& s, std::size_t) -> auto& { return s.detectionRange; });
}

// The world's limits: part of the environment in the file, of the obstacles in the panel.
void groundAndCeiling(Table& t) {
  t.group(G::Obstacles);
  t.advanced();
  t.number("environment.ground", "Ground", "m", kAltitudeOrNone, {-10, 100, 1, SettingScale::Linear},
           "Altitude (−z) of the ground, kept below the vehicle by the safety margin in constraint mode; null: none "
           "(an imported mission's is its home's).",
           [](auto& s, std::size_t) -> auto& { return s.environment.ground; })
      .optional = true;
  t.number("environment.ceiling", "Ceiling", "m", kAltitudeOrNone, {0, 500, 1, SettingScale::Linear},
           "Altitude (−z) the vehicle stays below by the safety margin in constraint mode; null: none.",
           [](auto& s, std::size_t) -> auto& { return s.environment.ceiling; })
      .optional = true;
}

void positionMpc(Table& t) {
  t.group(G::PositionMpc);
  t.number("position_mpc.k1", "k₁", "kg/s", kPositive, {0.1, 50, 2, SettingScale::Log},
           "Gain of the error state δ₁ = (m/k₁)ε₂ + ε₁, eq. (5).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.k1; });
  t.number("position_mpc.horizon", "Position horizon Pp·Ts", "s", kPositive, {0.1, 10, 2, SettingScale::Linear},
           "Prediction horizon of the position MPC (the paper: 3 s).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.horizon; })
      .apply = SettingApply::Restart;
  t.vector("position_mpc.Q", {"Q₁ εx", "Q₁ εy", "Q₁ εz", "Q₁ δx", "Q₁ δy", "Q₁ δz"}, "", kNonNegative, kWeight,
           "Diagonal entry of the state weight Q₁ on [ε₁; δ₁], eq. (9).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.Q; });
  t.vector("position_mpc.S", {"S₁ x", "S₁ y", "S₁ z"}, "", kPositive, kWeight,
           "Diagonal entry of the control weight S₁, eq. (9).", [](auto& s, std::size_t) -> auto& { return s.positionMpc.S; });
  t.number("position_mpc.alpha", "α₁", "", kFraction, kContraction,
           "Contraction factor: L₁ at the period's end ≤ α₁ L₁ at its start.",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.alpha; });
  t.advanced();
  t.vector("position_mpc.u_min", {"u min x", "u min y", "u min z"}, "", kAny, kBound,
           "Lower bound of the position controller's input u.", [](auto& s, std::size_t) -> auto& { return s.positionMpc.uMin; });
  t.vector("position_mpc.u_max", {"u max x", "u max y", "u max z"}, "", kAny, kBound,
           "Upper bound of the position controller's input u.", [](auto& s, std::size_t) -> auto& { return s.positionMpc.uMax; });
  t.group(G::Obstacles);
  t.number("position_mpc.epsilon", "Penalty ε", "", kPositive, {0.0001, 1, 4, SettingScale::Log},
           "Singularity guard of the penalty term K / (ε + ‖ξ − c‖²_Q), eq. (22).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.epsilon; });
  t.number("position_mpc.safety_margin", "Safety margin", "m", kMargin, {0, 0.5, 3, SettingScale::Linear},
           "Added to every obstacle radius in constraint mode, to absorb the attitude loop's lag.",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.safetyMargin; });
  t.group(G::PositionMpc);
  t.advanced();
  t.choice("position_mpc.contraction_state", "Contraction state",
           kContractionStateNames,
           "Whether the contraction constraint after a period's first sample starts from the nominal state of eq. (12) "
           "or from the measurement.",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.contractionState; });
  t.choice("position_mpc.lag_model", "Lag model", kLagModelNames,
           "How the predictions treat the measured attitude lag of eq. (7): left out (the paper), held over the "
           "horizon, decaying at the attitude loop's rate λ, or filtered: every command and the reference's "
           "feed-forward reach the model through the attitude loop's lag, identified from its settings, and what "
           "that misses of the measured lag decays at λ.",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.lagModel; });
  t.choice("position_mpc.command_slew", "Command slew", kCommandSlewNames,
           "Whether each horizontal command of a plan may change from one period to the next by at most what the "
           "attitude loop can turn the thrust by in one period at its torque bounds (γ_max Ts² / I, times m g / k1), "
           "or freely (the paper).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.commandSlew; });
  t.group(G::Obstacles);
  t.advanced();
  t.choice("position_mpc.obstacle_motion", "Obstacle motion",
           kObstacleMotionNames,
           "Whether the position MPC predicts a known obstacle moving on at its velocity over the horizon, or sees it "
           "where it is now (the paper's assumption).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.obstacleMotion; });
  t.choice("position_mpc.between_nodes", "Between nodes",
           kBetweenNodesNames,
           "Constraint mode: whether the chord between consecutive predicted positions must stay outside each "
           "obstacle (its ends kept outside sqrt(r² + (ℓ/2)²)), or only the positions themselves (the paper).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.betweenNodes; });
}

void attitudeMpc(Table& t) {
  t.group(G::AttitudeMpc);
  t.number("attitude_mpc.lambda", "λ", "", kPositive, {0.01, 50, 2, SettingScale::Log},
           "Weight λ of the attitude error, eq. (19).", [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.lambda; });
  t.number("attitude_mpc.horizon", "Attitude horizon Pr·Ts", "s", kPositive, {0.05, 5, 2, SettingScale::Linear},
           "Prediction horizon of the attitude MPC (the paper: 1 s).",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.horizon; })
      .apply = SettingApply::Restart;
  t.vector("attitude_mpc.Q", {"Q₂ x", "Q₂ y", "Q₂ z"}, "", kNonNegative, kWeight,
           "Diagonal entry of the angular-velocity-error weight Q₂.",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.Q; });
  t.vector("attitude_mpc.S", {"S₂ x", "S₂ y", "S₂ z"}, "", kPositive, kWeight, "Diagonal entry of the torque weight S₂.",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.S; });
  t.number("attitude_mpc.alpha", "α₂", "", kFraction, kContraction, "Contraction factor of the attitude loop.",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.alpha; });
  t.advanced();
  t.vector("attitude_mpc.gamma_min", {"γ min x", "γ min y", "γ min z"}, "N m", kAny, kBound,
           "Lower bound of the attitude controller's input γ.",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.gammaMin; });
  t.vector("attitude_mpc.gamma_max", {"γ max x", "γ max y", "γ max z"}, "N m", kAny, kBound,
           "Upper bound of the attitude controller's input γ.",
           [](auto& s, std::size_t) -> auto& { return s.attitudeMpc.gammaMax; });
}

// environment, sensors and model_error (environment.hpp). The sensors' sigmas apply live (the
// noise of each sample is drawn then); the wind and the model error are drawn when a run starts.
void uncertainWorld(Table& t) {
  // Realisations are drawn at t = 0: a change restarts the run.
  t.group(SettingGroup::Environment, SettingApply::Restart);
  Setting& seed = t.number("environment.seed", "Seed", "", kSeed, {0, 1000, 0, SettingScale::Linear},
                           "Seed of every random draw of a run (wind, noise, model error): same seed, same run.",
                           [](auto& s, std::size_t) -> auto& { return s.environment.seed; });
  seed.decimals = 0;
  t.vector("environment.wind.mean", {"Wind x", "Wind y", "Wind z"}, "m/s", kSpeed, {-10, 10, 1, SettingScale::Linear},
           "Mean wind, paper frame (z down); it acts through the vehicle's drag.",
           [](auto& s, std::size_t) -> auto& { return s.environment.wind.mean; });
  t.choice("environment.wind.turbulence", "Turbulence",
           kTurbulenceLevelNames,
           "Dryden turbulence: MIL-HDBK-1797 low-altitude levels, or the explicit sigma and scale length.",
           [](auto& s, std::size_t) -> auto& { return s.environment.wind.turbulence; });
  t.advanced();
  t.vector("environment.wind.sigma", {"Turbulence σ u", "Turbulence σ v", "Turbulence σ w"}, "m/s", kWindSigma,
           {0, 5, 2, SettingScale::Linear}, "Explicit turbulence intensity: longitudinal, lateral, vertical.",
           [](auto& s, std::size_t) -> auto& { return s.environment.wind.sigma; });
  t.vector("environment.wind.length", {"Scale length L u", "Scale length L v", "Scale length L w"}, "m", kLength,
           {1, 1000, 0, SettingScale::Log}, "Explicit Dryden scale lengths: longitudinal, lateral, vertical.",
           [](auto& s, std::size_t) -> auto& { return s.environment.wind.length; });
  t.number("environment.wind.altitude", "Altitude", "m", kMargin, {0, 300, 0, SettingScale::Linear},
           "Height above ground for the turbulence levels' scale lengths (10 ft at the least).",
           [](auto& s, std::size_t) -> auto& { return s.environment.wind.altitude; });
  t.number("environment.wind.gusts[i].start", "Gust start", "s", kNonNegative, {0, 60, 1, SettingScale::Linear},
           "When the 1 − cosine gust begins.",
           [](auto& s, std::size_t i) -> auto& { return s.environment.wind.gusts[i].start; });
  t.number("environment.wind.gusts[i].duration", "Gust duration", "s", kPositive, {0.1, 20, 1, SettingScale::Log},
           "Length of the gust; it peaks half-way.",
           [](auto& s, std::size_t i) -> auto& { return s.environment.wind.gusts[i].duration; });
  t.vector("environment.wind.gusts[i].amplitude", {"Gust x", "Gust y", "Gust z"}, "m/s", kSpeed,
           {-10, 10, 1, SettingScale::Linear}, "Peak wind of the gust, paper frame.",
           [](auto& s, std::size_t i) -> auto& { return s.environment.wind.gusts[i].amplitude; });
  t.group(SettingGroup::Estimator, SettingApply::Live);
  t.number("sensors.position_sigma", "Position noise σ", "m", kSensorNoise, {0, 0.5, 3, SettingScale::Linear},
           "Standard deviation of the measured position, per axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.positionSigma; });
  t.number("sensors.velocity_sigma", "Velocity noise σ", "m/s", kSensorNoise, {0, 0.5, 3, SettingScale::Linear},
           "Standard deviation of the measured velocity, per axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.velocitySigma; });
  t.number("sensors.attitude_sigma", "Attitude noise σ", "rad", kSensorNoise, {0, 0.1, 4, SettingScale::Linear},
           "Standard deviation of the measured attitude's rotation-vector error, per axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.attitudeSigma; });
  t.number("sensors.rate_sigma", "Rate noise σ", "rad/s", kSensorNoise, {0, 0.5, 3, SettingScale::Linear},
           "Standard deviation of the measured angular velocity, per axis, of each gyro sample at 1 kHz (the filter's delta angle integrates them).",
           [](auto& s, std::size_t) -> auto& { return s.sensors.rateSigma; });
  t.group(SettingGroup::Environment, SettingApply::Restart);
  t.advanced();
  t.choice("model_error.sign", "Model error sign",
           kModelErrorSignNames,
           "Random: each magnitude gets a sign drawn per run; fixed: the signed values apply.",
           [](auto& s, std::size_t) -> auto& { return s.modelError.sign; });
  t.number("model_error.mass", "Mass error", "", kModelError, {-0.5, 0.5, 2, SettingScale::Linear},
           "Fraction by which the controllers' mass is off (the plant keeps the vehicle's).",
           [](auto& s, std::size_t) -> auto& { return s.modelError.mass; });
  t.vector("model_error.inertia", {"Inertia error x", "Inertia error y", "Inertia error z"}, "", kModelError,
           {-0.5, 0.5, 2, SettingScale::Linear}, "Fraction by which the controllers' inertia is off, per axis.",
           [](auto& s, std::size_t) -> auto& { return s.modelError.inertia; });
}

std::vector<Setting> buildSettings() {
  Table t;
  vehicleAndReference(t);
  obstaclesAndRun(t);
  positionMpc(t);
  attitudeMpc(t);
  uncertainWorld(t);
  groundAndCeiling(t);
  estimation(t);
  std::vector<Setting> table = t.take();
  const Scenario defaults;
  for (Setting& s : table) {
    if (s.list == SettingList::None) s.defaultValue = s.get(defaults, 0);
    if (!s.inItem && !s.optional) continue;
    s.applies = [inItem = s.inItem, optional = s.optional, get = s.get](const Scenario& sc, std::size_t i) {
      return (!inItem || inItem(sc, i)) && (!optional || std::isfinite(get(sc, i)));
    };
  }
  return table;
}

const std::map<std::string, const Setting*>& index() {
  static const std::map<std::string, const Setting*> map = [] {
    std::map<std::string, const Setting*> m;
    for (const Setting& s : settings()) m.emplace(s.path, &s);
    return m;
  }();
  return map;
}

bool sameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

std::string formatShortest(double value) {
  return QByteArray::number(value, 'g', QLocale::FloatingPointShortest).toStdString();
}

const char* toString(SettingGroup group) {
  switch (group) {
    case SettingGroup::Vehicle: return "vehicle";
    case SettingGroup::Reference: return "reference";
    case SettingGroup::PositionMpc: return "position_mpc";
    case SettingGroup::AttitudeMpc: return "attitude_mpc";
    case SettingGroup::Obstacles: return "obstacles";
    case SettingGroup::Run: return "run";
    case SettingGroup::Environment: return "environment";
    case SettingGroup::Advanced: return "advanced";
    case SettingGroup::Estimator: return "estimator";
  }
  return "advanced";
}

const char* groupLabel(SettingGroup group) {
  switch (group) {
    case SettingGroup::Vehicle: return "Vehicle";
    case SettingGroup::Reference: return "Reference";
    case SettingGroup::PositionMpc: return "Position MPC";
    case SettingGroup::AttitudeMpc: return "Attitude MPC";
    case SettingGroup::Obstacles: return "Obstacles";
    case SettingGroup::Run: return "Run";
    case SettingGroup::Environment: return "Environment";
    case SettingGroup::Advanced: return "Advanced";
    case SettingGroup::Estimator: return "Estimator";
  }
  return "Advanced";
}

bool LegalRange::contains(double value) const {
  if (infinityAllowed && value == kInf) return true;
  if (!std::isfinite(value)) return false;
  const bool aboveMin = minInclusive ? value >= min : value > min;
  const bool belowMax = maxInclusive ? value <= max : value < max;
  return aboveMin && belowMax;
}

std::string LegalRange::problem(double value) const {
  if (contains(value)) return {};
  if (!std::isfinite(value)) return "must be a finite number (got " + formatShortest(value) + ")";
  const bool hasMin = min > -kInf, hasMax = max < kInf;
  std::string rule;
  if (hasMin && hasMax) {
    rule = std::string("must be in ") + (minInclusive ? "[" : "(") + formatShortest(min) + ", " + formatShortest(max) +
           (maxInclusive ? "]" : ")");
  } else if (hasMin) {
    rule = std::string("must be ") + (minInclusive ? ">= " : "> ") + formatShortest(min);
  } else {
    rule = std::string("must be ") + (maxInclusive ? "<= " : "< ") + formatShortest(max);
  }
  return rule + " (got " + formatShortest(value) + ")";
}

double LegalRange::lowestLegal() const {
  if (min == -kInf) return -kInf;
  return minInclusive ? min : std::nextafter(min, kInf);
}

double LegalRange::highestLegal() const {
  if (max == kInf) return kInf;
  return maxInclusive ? max : std::nextafter(max, -kInf);
}

const std::vector<Setting>& settings() {
  static const std::vector<Setting> table = buildSettings();
  return table;
}

const Setting* findSetting(const std::string& templatePath) {
  const auto& m = index();
  const auto it = m.find(templatePath);
  return it == m.end() ? nullptr : it->second;
}

std::string settingPath(const Setting& setting, std::size_t item) {
  const std::size_t at = setting.path.find("[i]");
  if (setting.list == SettingList::None || at == std::string::npos) return setting.path;
  return setting.path.substr(0, at) + "[" + std::to_string(item) + "]" + setting.path.substr(at + 3);
}

std::string settingPath(const SettingRef& ref) { return settingPath(*ref.setting, ref.item); }

std::size_t itemCount(const Scenario& scenario, SettingList list) {
  switch (list) {
    case SettingList::None: return 1;
    case SettingList::Obstacles: return scenario.obstacles.size();
    case SettingList::Waypoints: return scenario.reference.waypoints.size();
    case SettingList::Gusts: return scenario.environment.wind.gusts.size();
  }
  return 0;
}

bool resolveSetting(const Scenario& scenario, const std::string& path, SettingRef* ref, std::string* error) {
  std::string templatePath = path;
  std::size_t item = 0;
  bool indexed = false;
  for (const char* prefix : {"obstacles[", "reference.waypoints[", "environment.wind.gusts["}) {
    const std::string p = prefix;
    if (path.rfind(p, 0) != 0) continue;
    const std::size_t close = path.find(']', p.size());
    const std::string digits = close == std::string::npos ? "" : path.substr(p.size(), close - p.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) break;
    errno = 0;
    const unsigned long long n = std::strtoull(digits.c_str(), nullptr, 10);
    if (errno == ERANGE) {  // beyond any list: names no item (not a wrapped-around one)
      templatePath.clear();
      break;
    }
    item = static_cast<std::size_t>(n);
    indexed = true;
    templatePath = p + "i" + path.substr(close);
    break;
  }
  const Setting* setting = templatePath.empty() ? nullptr : findSetting(templatePath);
  if (setting == nullptr || (setting->list != SettingList::None) != indexed ||
      item >= itemCount(scenario, setting->list)) {
    if (error) *error = path + ": no such setting in this scenario";
    return false;
  }
  ref->setting = setting;
  ref->item = item;
  return true;
}

std::vector<SettingRef> concreteSettings(const Scenario& scenario) {
  std::vector<SettingRef> refs;
  for (const Setting& s : settings()) {
    const std::size_t n = itemCount(scenario, s.list);
    for (std::size_t i = 0; i < n; ++i)
      if (!s.applies || s.applies(scenario, i)) refs.push_back(SettingRef{&s, i});
  }
  return refs;
}

double settingValue(const Scenario& scenario, const SettingRef& ref) { return ref.setting->get(scenario, ref.item); }

void setSettingValue(Scenario& scenario, const SettingRef& ref, double value) {
  ref.setting->set(scenario, ref.item, value);
}

bool setSetting(Scenario* scenario, const std::string& path, double value, std::string* error) {
  SettingRef ref;
  if (!resolveSetting(*scenario, path, &ref, error)) return false;
  if (ref.setting->kind == SettingKind::Choice) {
    // Checked here: the index of a choice is this API's encoding, not a value of the file.
    if (value != std::floor(value) || !ref.setting->legal.contains(value)) {
      std::string names;
      for (const std::string& c : ref.setting->choices) names += (names.empty() ? "" : ", ") + c;
      if (error) *error = path + ": a choice (" + names + "), given by its index 0.." +
                          std::to_string(ref.setting->choices.size() - 1) + " (got " + formatShortest(value) + ")";
      return false;
    }
  }
  Scenario next = *scenario;
  setSettingValue(next, ref, value);
  if (std::string invalid = validateScenario(next); !invalid.empty()) {
    if (error) *error = std::move(invalid);
    return false;
  }
  *scenario = std::move(next);
  return true;
}

std::vector<std::string> changedSettings(const Scenario& a, const Scenario& b) {
  std::vector<std::string> changed;
  if (a.obstacles.size() != b.obstacles.size()) changed.push_back("obstacles");
  if (a.reference.waypoints.size() != b.reference.waypoints.size()) changed.push_back("reference.waypoints");
  if (a.environment.wind.gusts.size() != b.environment.wind.gusts.size()) changed.push_back("environment.wind.gusts");
  for (const Setting& s : settings()) {
    const std::size_t n = std::min(itemCount(a, s.list), itemCount(b, s.list));
    for (std::size_t i = 0; i < n; ++i)
      if (!sameValue(s.get(a, i), s.get(b, i))) changed.push_back(settingPath(s, i));
  }
  return changed;
}

bool needsRestart(const Scenario& a, const Scenario& b) {
  // The wind of a run is drawn at its start, gusts included.
  if (a.environment.wind.gusts.size() != b.environment.wind.gusts.size()) return true;
  for (const Setting& s : settings()) {
    if (s.apply != SettingApply::Restart) continue;
    const std::size_t n = std::min(itemCount(a, s.list), itemCount(b, s.list));
    for (std::size_t i = 0; i < n; ++i)
      if (!sameValue(s.get(a, i), s.get(b, i))) return true;
  }
  return false;
}

}  // namespace mpc
