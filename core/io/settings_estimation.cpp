// The settings of the state estimator, the sensors it fuses and the obstacle margins it sets
// (docs/estimation.md).
#include "core/io/settings_table.hpp"

namespace mpc {
namespace settings_table {
namespace {

constexpr Display kNoiseDisplay{0, 1, 3, SettingScale::Linear};
// s: a second late is a receiver's fault, not a delay to fuse around (PX4's EKF2_GPS_DELAY
// allows up to 300 ms).
constexpr LegalRange kFixDelay{0, true, 1, true};

}  // namespace

void estimation(Table& t) {
  t.group(SettingGroup::Estimator, SettingApply::Restart);
  t.choice("sensors.preset", "Sensor preset", kSensorPresetNames,
           "Named sensor figures: ideal, rtk (RTK-grade fixes), gnss (PX4 EKF2's default noise); custom: as given. "
           "Choosing one sets every sensor figure.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.preset; });
  t.last().set = [](Scenario& sc, std::size_t, double v) {
    applySensorPreset(sc.sensors, kSensorPresetNames.entries[static_cast<std::size_t>(std::lround(v))].value);
  };
  t.last().fileBefore = "position_sigma";  // first in the file: the figures after it override the preset's
  t.advanced();  // the figures a preset sets
  t.number("sensors.accel_sigma", "Accelerometer noise σ", "m/s²", kSensorNoise, kNoiseDisplay,
           "Standard deviation of the accelerometer's sample, per axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.accelSigma; });
  t.number("sensors.accel_bias_sigma", "Accelerometer bias σ", "m/s²", kNonNegative, {0, 0.5, 3, SettingScale::Linear},
           "Standard deviation of the accelerometer's turn-on bias, per body axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.accelBiasSigma; });
  t.number("sensors.accel_bias_walk", "Accelerometer bias walk", "m/s²/√s", kNonNegative,
           {0, 0.05, 4, SettingScale::Linear}, "Random walk of the accelerometer's bias.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.accelBiasWalk; });
  t.number("sensors.gyro_bias_sigma", "Gyro bias σ", "rad/s", kNonNegative, {0, 0.05, 4, SettingScale::Linear},
           "Standard deviation of the gyro's turn-on bias, per body axis.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.gyroBiasSigma; });
  t.number("sensors.fix_rate", "Fix rate", "Hz", kNonNegative, {0, 50, 1, SettingScale::Linear},
           "Rate of the position and velocity fixes (rounded to whole control samples); 0: one every sample.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.fixRate; });
  t.number("sensors.fix_delay", "Fix delay", "s", kFixDelay, {0, 1, 2, SettingScale::Linear},
           "Time from a position/velocity fix's validity to its arrival at the estimator (rounded to whole "
           "control samples); 0: at once.",
           [](auto& s, std::size_t) -> auto& { return s.sensors.fixDelay; });

  t.group(SettingGroup::Estimator, SettingApply::Restart);
  t.choice("estimator.kind", "Estimator",
           kEstimatorKindNames,
           "kalman: the controllers fly on a Kalman filter's estimate; none: on the raw measurement (the paper).",
           [](auto& s, std::size_t) -> auto& { return s.estimator.kind; });
  t.choice("estimator.disturbance", "Disturbance estimate",
           kDisturbanceEstimateNames,
           "Whether the filter estimates the unknown force (wind, drag, a wrong mass) and the position MPC "
           "counters it (offset-free MPC).",
           [](auto& s, std::size_t) -> auto& { return s.estimator.disturbance; });
  t.advanced();
  t.number("estimator.noise_scale", "Assumed noise scale", "", kPositive, {0.1, 10, 2, SettingScale::Log},
           "The filter assumes the sensors' figures times this; 1: it knows its sensors.",
           [](auto& s, std::size_t) -> auto& { return s.estimator.noiseScale; });
  t.number("estimator.disturbance_walk", "Disturbance walk", "m/s²/√s", kNonNegative, {0, 5, 2, SettingScale::Linear},
           "How fast the filter lets the disturbance acceleration change (its random walk).",
           [](auto& s, std::size_t) -> auto& { return s.estimator.disturbanceWalk; });
  t.choice("estimator.delay_compensation", "Fix delay compensation", kDelayCompensationNames,
           "true: a late fix is fused at its time of validity and the estimate replayed to now; false: as if "
           "it were taken now (the naive filter, for studies).",
           [](auto& s, std::size_t) -> auto& { return s.estimator.delayCompensation; });

  t.group(SettingGroup::Estimator);
  t.number("position_mpc.collision_risk", "Collision risk", "", kRisk, {1e-5, 0.5, 5, SettingScale::Log},
           "Probability per flight the obstacle margins allow; each obstacle grows by the estimate's σ along its "
           "normal times Φ⁻¹(1 − risk / obstacles); null: off (only the safety margin).",
           [](auto& s, std::size_t) -> auto& { return s.positionMpc.collisionRisk; })
      .fileBefore = "contraction_state";
}

}  // namespace settings_table
}  // namespace mpc
