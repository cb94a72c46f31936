// The scenario file's layout: vehicle, reference, obstacles, run and controller settings (the
// mission additions and the uncertain world are in scenario_layout_world.cpp).
#include <array>
#include <string>

#include "core/io/scenario_format.hpp"

namespace mpc {
namespace scenario_format {
namespace {

constexpr std::array<ObstacleShape, 4> kShapes{ObstacleShape::Sphere, ObstacleShape::Cylinder, ObstacleShape::Box,
                                               ObstacleShape::Prism};
constexpr std::array<AvoidanceMode, 3> kAvoidanceModes{AvoidanceMode::None, AvoidanceMode::Penalty,
                                                       AvoidanceMode::Constraints};
constexpr std::array<ContractionState, 2> kContractionStates{ContractionState::Nominal, ContractionState::Measured};
constexpr std::array<LagModel, 4> kLagModels{LagModel::None, LagModel::Held, LagModel::Decaying, LagModel::Filtered};
constexpr std::array<ReferenceProfile, 2> kProfiles{ReferenceProfile::Smooth, ReferenceProfile::Constant};
constexpr std::array<StartState, 3> kStartStates{StartState::Auto, StartState::Rest, StartState::Moving};
constexpr std::array<ObstacleMotion, 2> kObstacleMotions{ObstacleMotion::Predicted, ObstacleMotion::Static};
constexpr std::array<BetweenNodes, 2> kBetweenNodes{BetweenNodes::Chord, BetweenNodes::None};

void bounds(Visitor& v, const char* minKey, Vec3& lower, const char* maxKey, Vec3& upper) {
  numbers(v, minKey, lower);
  numbers(v, maxKey, upper);
  for (int i = 0; i < 3; ++i) {
    v.require(lower[i] <= upper[i], minKey,
              std::string("must not exceed ") + maxKey + " (component " + std::to_string(i) + ": " +
                  formatNumber(lower[i]) + " > " + formatNumber(upper[i]) + ")");
  }
}

void horizon(Visitor& v, double& value, double sampleTime) {
  v.number("horizon", value);
  v.require(value >= sampleTime, "horizon",
            "must be >= sample_time (" + formatNumber(sampleTime) + ") (got " + formatNumber(value) + ")");
  v.require(value / sampleTime <= kMaxHorizonSamples, "horizon",
            "must be at most " + formatNumber(kMaxHorizonSamples) + " samples (got " + formatNumber(value) +
                " s at sample_time " + formatNumber(sampleTime) + ")");
}

void describeObstacle(Visitor& v, Obstacle& o) {
  // Read first, whatever its place in the file: the weights default to the paper's for the shape.
  if (choice(v, "shape", o.shape, kShapes, "shape")) {
    o = o.shape == ObstacleShape::Sphere   ? Obstacle::sphere(o.center, o.radius)
        : o.shape == ObstacleShape::Cylinder ? Obstacle::cylinder(o.center, o.radius)
        : o.shape == ObstacleShape::Box      ? Obstacle::box(o.center, o.size, o.yaw)
                                             : Obstacle::prism(o.vertices, o.bottom, o.top);
  }
  numbers(v, "center", o.center);
  v.number("radius", o.radius);
  numbers(v, "velocity", o.velocity);
  describeShapeExtent(v, o);
  v.object("penalty", [&] {
    v.number("K", o.penaltyK);
    numbers(v, "Q", o.penaltyQ);
  });
  v.object("constraint", [&] {
    numbers(v, "P", o.constraintP);
    v.require(o.constraintP.maxCoeff() > 0, "P", "needs an entry > 0 (with P = 0 the constraint can never hold)");
  });
}

}  // namespace

void describeScenario(Visitor& v, Scenario& s) {
  v.header();
  describeGeoOrigin(v, s.geoOrigin);
  v.object("vehicle", [&] {
    v.number("mass", s.vehicle.mass);
    numbers(v, "inertia", s.vehicle.inertia);
    v.number("gravity", s.vehicle.gravity);
    numbers(v, "drag", s.vehicle.drag);
    v.number("thrust_max", s.vehicle.thrustMax);
    numbers(v, "torque_max", s.vehicle.torqueMax);
  });
  v.object("reference", [&] {
    std::vector<Vec3>& waypoints = s.reference.waypoints;
    list(v, "waypoints", waypoints, [&](Key key, std::size_t i, Vec3& point) {
      numbers(v, key, point);
      if (i > 0) {
        v.require(point != waypoints[i - 1], key,
                  "repeats waypoints[" + std::to_string(i - 1) + "] (zero-length segment)");
      }
    });
    v.require(waypoints.size() >= 2, "waypoints",
              "need at least 2 waypoints (got " + std::to_string(waypoints.size()) + ")");
    v.number("speed", s.reference.speed);
    v.number("yaw", s.reference.yaw);
    // Absent in files saved before the profiles existed: those get the smooth default.
    choice(v, "profile", s.reference.profile, kProfiles, "reference profile");
    v.number("acceleration", s.reference.acceleration);
    choice(v, "start", s.reference.start, kStartStates, "start state");
    describeMissionTiming(v, s.reference);
  });
  list(v, "obstacles", s.obstacles,
       [&](Key key, std::size_t, Obstacle& o) { v.object(key, [&] { describeObstacle(v, o); }); });
  describeBoundaries(v, s.boundaries);
  choice(v, "avoidance", s.avoidance, kAvoidanceModes, "avoidance mode");
  v.number("sample_time", s.sampleTime);
  v.autoNumber("duration", s.duration, kAutoDuration);
  {
    const double duration = runDuration(s);
    v.require(duration / s.sampleTime <= kMaxRunSamples, "duration",
              "must be at most " + formatNumber(kMaxRunSamples) + " samples (got " + formatNumber(duration) + " s" +
                  (s.duration == kAutoDuration ? " from \"auto\"" : "") + " at sample_time " +
                  formatNumber(s.sampleTime) + ")");
  }
  v.number("detection_range", s.detectionRange);
  v.object("position_mpc", [&] {
    PositionMpcParams& p = s.positionMpc;
    v.number("k1", p.k1);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q);
    numbers(v, "S", p.S);  // S must be positive definite
    v.number("alpha", p.alpha);
    bounds(v, "u_min", p.uMin, "u_max", p.uMax);
    v.number("epsilon", p.epsilon);
    v.number("safety_margin", p.safetyMargin);
    v.number("collision_risk", p.collisionRisk);
    choice(v, "contraction_state", p.contractionState, kContractionStates, "contraction state");
    choice(v, "lag_model", p.lagModel, kLagModels, "lag model");
    choice(v, "obstacle_motion", p.obstacleMotion, kObstacleMotions, "obstacle motion");
    choice(v, "between_nodes", p.betweenNodes, kBetweenNodes, "between-nodes guarantee");
  });
  v.object("attitude_mpc", [&] {
    AttitudeMpcParams& p = s.attitudeMpc;
    v.number("lambda", p.lambda);
    horizon(v, p.horizon, s.sampleTime);
    numbers(v, "Q", p.Q);
    numbers(v, "S", p.S);
    v.number("alpha", p.alpha);
    bounds(v, "gamma_min", p.gammaMin, "gamma_max", p.gammaMax);
  });
  describeUncertainty(v, s);
}

}  // namespace scenario_format
}  // namespace mpc
