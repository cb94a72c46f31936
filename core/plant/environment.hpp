#pragma once
// The uncertain world around the vehicle: wind (mean, Dryden turbulence, 1 - cosine gusts), the
// sensors' noise and the controllers' model error. Plain settings, and the generators that draw
// a realisation from `EnvironmentParams::seed` (random.hpp). All defaults are the ideal world:
// no wind, exact measurements, exact model.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/plant/choice_names.hpp"
#include "core/plant/dryden.hpp"
#include "core/plant/random.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

// MIL-HDBK-1797 low-altitude intensities (wind at 20 ft: 15, 30, 45 kt), or sigma and L as given.
enum class TurbulenceLevel { None, Light, Moderate, Severe, Explicit };
inline constexpr ChoiceNames<TurbulenceLevel, 5> kTurbulenceLevelNames{"turbulence level", {{{TurbulenceLevel::None, "none"}, {TurbulenceLevel::Light, "light"}, {TurbulenceLevel::Moderate, "moderate"}, {TurbulenceLevel::Severe, "severe"}, {TurbulenceLevel::Explicit, "explicit"}}}};
inline const char* toString(TurbulenceLevel value) { return kTurbulenceLevelNames.name(value); }

// The "1 - cosine" discrete gust: amplitude/2 (1 - cos(2 pi (t - start) / duration)) over
// [start, start + duration], zero outside; it peaks at `amplitude` half-way.
struct Gust {
  double start = 0.0;     // s
  double duration = 1.0;  // s, > 0
  Vec3 amplitude = Vec3::Zero();  // m/s, inertial
  Vec3 at(double t) const;
};

struct WindParams {
  Vec3 mean = Vec3::Zero();  // m/s, inertial (e3 down)
  TurbulenceLevel turbulence = TurbulenceLevel::None;
  // Explicit: sigma (m/s) and scale length L (m) of the longitudinal, lateral and vertical
  // components. The levels fill them in from `altitude` (turbulenceAxes()).
  Vec3 sigma = Vec3::Zero();
  Vec3 length = Vec3(200, 200, 50);
  double altitude = 3.048;  // m above ground, for the levels' scale lengths (clamped to 10..1000 ft)
  std::vector<Gust> gusts;
};

struct EnvironmentParams {
  // An integer in [0, 2^53], kept as a double like every setting (settings.hpp); seedValue() is
  // what the generators take.
  double seed = 1;
  std::uint64_t seedValue() const { return static_cast<std::uint64_t>(seed); }
  WindParams wind;
  // Altitudes (m, -z) of the ground and of a ceiling, enforced in constraint mode with the safety
  // margin; +infinity (null in a file): none.
  double ground = std::numeric_limits<double>::infinity();
  double ceiling = std::numeric_limits<double>::infinity();
};

// Named sets of sensor figures (applySensorPreset; docs/estimation.md gives their sources).
// Custom: the figures as given.
enum class SensorPreset { Custom, Ideal, Rtk, Gnss };
inline constexpr ChoiceNames<SensorPreset, 4> kSensorPresetNames{"sensor preset", {{{SensorPreset::Custom, "custom"}, {SensorPreset::Ideal, "ideal"}, {SensorPreset::Rtk, "rtk"}, {SensorPreset::Gnss, "gnss"}}}};
inline const char* toString(SensorPreset value) { return kSensorPresetNames.name(value); }

// Gaussian noise on what the controllers measure, one sigma per component, and the inertial
// sensors an estimator fuses (core/plant/imu.hpp).
struct SensorParams {
  double positionSigma = 0.0;  // m
  double velocitySigma = 0.0;  // m/s
  double attitudeSigma = 0.0;  // rad, a rotation vector R_measured = R exp(sigma n)
  double rateSigma = 0.0;      // rad/s, the gyro's white noise
  bool any() const { return positionSigma > 0 || velocitySigma > 0 || attitudeSigma > 0 || rateSigma > 0; }
  SensorPreset preset = SensorPreset::Custom;
  double accelSigma = 0.0;      // m/s^2, the accelerometer's white noise per sample
  double accelBiasSigma = 0.0;  // m/s^2, its turn-on bias per body axis
  double accelBiasWalk = 0.0;   // m/s^2/sqrt(s), the bias's random walk
  double gyroBiasSigma = 0.0;   // rad/s, the gyro's turn-on bias per body axis
  // Hz at which position and velocity fixes arrive; 0: one at every control sample. The inertial
  // sensors and the attitude report at every sample.
  double fixRate = 0.0;
  // s between a fix's time of validity and its arrival at the estimator (PX4's EKF2_GPS_DELAY).
  double fixDelay = 0.0;
  bool anyInertial() const { return accelSigma > 0 || accelBiasSigma > 0 || accelBiasWalk > 0 || gyroBiasSigma > 0; }
};
// The preset's figures into `sensors` (Custom leaves them), the preset recorded.
void applySensorPreset(SensorParams& sensors, SensorPreset preset);

// The controllers' mass and inertia are the plant's times (1 + error), each error in (-1, 1).
// With a Random sign the given magnitudes (|error|) get a sign drawn per run (per axis for the inertia); Fixed applies them as
// signed.
enum class ModelErrorSign { Random, Fixed };
inline constexpr ChoiceNames<ModelErrorSign, 2> kModelErrorSignNames{"sign", {{{ModelErrorSign::Random, "random"}, {ModelErrorSign::Fixed, "fixed"}}}};
inline const char* toString(ModelErrorSign value) { return kModelErrorSignNames.name(value); }

struct ModelErrorParams {
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();
  ModelErrorSign sign = ModelErrorSign::Random;
  bool any() const { return mass != 0.0 || inertia != Vec3::Zero(); }
};

struct TurbulenceAxes {
  Vec3 sigma = Vec3::Zero();
  Vec3 length = Vec3::Ones();
};
// The sigma and L of a level at `altitude` (MIL-HDBK-1797 low altitude, h in ft clamped to
// [10, 1000]): sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
TurbulenceAxes turbulenceAxes(const WindParams& wind);

// The wind of one realisation, sampled once per control period (held over it).
class WindField {
 public:
  // `airspeed` (m/s) converts the scale lengths to correlation times (floored at 1 m/s).
  WindField(const WindParams& wind, double airspeed, double sampleTime, std::uint64_t seed);
  // The wind at the k-th call's time t = k Ts; call once per period, in order.
  Vec3 next(double t);

 private:
  WindParams params_;
  Rng rng_;
  bool turbulent_ = false;
  DrydenFilter u_, v_, w_;
  Mat3 axes_ = Mat3::Identity();  // columns: longitudinal, lateral, vertical directions
};

// The state as the sensors report it.
VehicleState measureState(const VehicleState& truth, const SensorParams& sensors, Rng& rng);

// The vehicle the controllers believe in.
VehicleParams controllerVehicle(const VehicleParams& plant, const ModelErrorParams& error, Rng& rng);

}  // namespace mpc
