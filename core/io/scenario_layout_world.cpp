// The scenario file's layout, continued: the mission additions of a reference (holds, segment
// speeds), the geo origin and boundaries of an imported mission, and the uncertain world
// (environment, sensors, model error).
#include <array>
#include <cmath>
#include <string>

#include "core/io/geodesy.hpp"
#include "core/io/scenario_format.hpp"
#include "core/plant/shapes.hpp"

namespace mpc {
namespace scenario_format {
namespace {

constexpr std::array<SensorPreset, 4> kSensorPresets{SensorPreset::Custom, SensorPreset::Ideal, SensorPreset::Rtk,
                                                    SensorPreset::Gnss};
constexpr std::array<EstimatorKind, 2> kEstimatorKinds{EstimatorKind::Kalman, EstimatorKind::None};
constexpr std::array<DisturbanceEstimate, 2> kDisturbanceEstimates{DisturbanceEstimate::On, DisturbanceEstimate::Off};

constexpr std::array<ModelErrorSign, 2> kModelErrorSigns{ModelErrorSign::Random, ModelErrorSign::Fixed};
constexpr std::array<TurbulenceLevel, 5> kTurbulenceLevels{TurbulenceLevel::None, TurbulenceLevel::Light,
                                                           TurbulenceLevel::Moderate, TurbulenceLevel::Severe,
                                                           TurbulenceLevel::Explicit};

void describeWind(Visitor& v, WindParams& w) {
  numbers(v, "mean", w.mean);
  choice(v, "turbulence", w.turbulence, kTurbulenceLevels, "turbulence level");
  numbers(v, "sigma", w.sigma);
  numbers(v, "length", w.length);
  v.number("altitude", w.altitude);
  list(v, "gusts", w.gusts, [&](Key key, std::size_t, Gust& g) {
    v.object(key, [&] {
      v.number("start", g.start);
      v.number("duration", g.duration);
      numbers(v, "amplitude", g.amplitude);
    });
  });
}

}  // namespace

// The mission additions of a reference: optional; shorter lists mean "no hold" / `speed`.
void describeMissionTiming(Visitor& v, ReferenceSpec& r) {
  const LegalRange holdRange{0, true, kMaxRunSamples, true};
  const LegalRange speedRange{0, false};
  if (v.present("hold_times", !r.holdTimes.empty())) {
    list(v, "hold_times", r.holdTimes, [&](Key key, std::size_t, double& hold) { v.dataNumber(key, hold, holdRange); });
  }
  v.require(r.holdTimes.size() <= r.waypoints.size(), "hold_times",
            "has more entries (" + std::to_string(r.holdTimes.size()) + ") than waypoints (" +
                std::to_string(r.waypoints.size()) + ")");
  if (v.present("segment_speeds", !r.segmentSpeeds.empty())) {
    list(v, "segment_speeds", r.segmentSpeeds,
         [&](Key key, std::size_t, double& speed) { v.dataNumber(key, speed, speedRange); });
  }
  const std::size_t segments = r.waypoints.empty() ? 0 : r.waypoints.size() - 1;
  v.require(r.segmentSpeeds.size() <= segments, "segment_speeds",
            "has more entries (" + std::to_string(r.segmentSpeeds.size()) + ") than segments (" +
                std::to_string(segments) + ")");
}

void describeGeoOrigin(Visitor& v, std::optional<GeoPoint>& origin) {
  if (!v.present("geo_origin", origin.has_value())) return;
  if (!origin) origin = GeoPoint{};
  double values[3] = {origin->latitude, origin->longitude, origin->altitude};
  v.dataNumbers("geo_origin", values, 3, LegalRange{});
  *origin = GeoPoint{values[0], values[1], values[2]};
  const std::string problem = geoPointProblem(*origin);
  v.require(problem.empty(), "geo_origin", problem + " ([latitude deg, longitude deg, altitude m AMSL])");
}

void describeBoundaries(Visitor& v, std::vector<Boundary>& boundaries) {
  if (!v.present("boundaries", !boundaries.empty())) return;
  const LegalRange coordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
  list(v, "boundaries", boundaries, [&](Key key, std::size_t, Boundary& b) {
    v.object(key, [&] {
      list(v, "vertices", b.vertices,
           [&](Key vertex, std::size_t, Eigen::Vector2d& p) { v.dataNumbers(vertex, p.data(), 2, coordinate); });
      v.require(b.vertices.size() >= 3, "vertices",
                "need at least 3 vertices (got " + std::to_string(b.vertices.size()) + ")");
    });
  });
}

void describeShapeExtent(Visitor& v, Obstacle& o) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (o.shape == ObstacleShape::Box) {
    numbers(v, "size", o.size);
    v.number("yaw", o.yaw);
  }
  if (o.shape == ObstacleShape::Prism) {
    const LegalRange coordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
    list(v, "vertices", o.vertices,
         [&](Key vertex, std::size_t, Eigen::Vector2d& p) { v.dataNumbers(vertex, p.data(), 2, coordinate); });
    const std::string problem = polygonProblem(o.vertices);
    v.require(problem.empty(), "vertices", problem);
  }
  if (o.shape == ObstacleShape::Cylinder || o.shape == ObstacleShape::Prism) {
    if (v.present("bottom", o.bottom != -kInf)) v.number("bottom", o.bottom);
    if (v.present("top", o.top != kInf)) v.number("top", o.top);
    v.require(o.bottom < o.top, "top",
              "must be above bottom (" + formatNumber(o.bottom) + " >= " + formatNumber(o.top) + ")");
  }
}

void describeUncertainty(Visitor& v, Scenario& s) {
  v.object("environment", [&] {
    v.number("seed", s.environment.seed);
    v.require(s.environment.seed == std::floor(s.environment.seed), "seed",
              "must be an integer (got " + formatNumber(s.environment.seed) + ")");
    v.object("wind", [&] { describeWind(v, s.environment.wind); });
    if (v.present("ground", std::isfinite(s.environment.ground))) v.number("ground", s.environment.ground);
    if (v.present("ceiling", std::isfinite(s.environment.ceiling))) v.number("ceiling", s.environment.ceiling);
    v.require(!std::isfinite(s.environment.ceiling) || !std::isfinite(s.environment.ground) ||
                  s.environment.ground < s.environment.ceiling,
              "ceiling", "must be above ground (" + formatNumber(s.environment.ground) + " >= " +
                             formatNumber(s.environment.ceiling) + ")");
  });
  v.object("sensors", [&] {
    // Read first: a preset sets every figure, and the file's figures after it override its own.
    if (choice(v, "preset", s.sensors.preset, kSensorPresets, "sensor preset"))
      applySensorPreset(s.sensors, s.sensors.preset);
    v.number("position_sigma", s.sensors.positionSigma);
    v.number("velocity_sigma", s.sensors.velocitySigma);
    v.number("attitude_sigma", s.sensors.attitudeSigma);
    v.number("rate_sigma", s.sensors.rateSigma);
    v.number("accel_sigma", s.sensors.accelSigma);
    v.number("accel_bias_sigma", s.sensors.accelBiasSigma);
    v.number("accel_bias_walk", s.sensors.accelBiasWalk);
    v.number("gyro_bias_sigma", s.sensors.gyroBiasSigma);
    v.number("fix_rate", s.sensors.fixRate);
  });
  v.object("model_error", [&] {
    ModelErrorParams& e = s.modelError;
    choice(v, "sign", e.sign, kModelErrorSigns, "sign");
    v.number("mass", e.mass);
    numbers(v, "inertia", e.inertia);
  });
  // Absent in files saved before the estimator existed: those get the defaults (the Kalman filter).
  v.object("estimator", [&] {
    EstimatorParams& e = s.estimator;
    choice(v, "kind", e.kind, kEstimatorKinds, "estimator kind");
    choice(v, "disturbance", e.disturbance, kDisturbanceEstimates, "disturbance estimate");
    v.number("noise_scale", e.noiseScale);
    v.number("disturbance_walk", e.disturbanceWalk);
  });
}

}  // namespace scenario_format
}  // namespace mpc
