#include "core/plant/environment.hpp"

#include <algorithm>
#include <cmath>

namespace mpc {

void applySensorPreset(SensorParams& s, SensorPreset preset) {
  s.preset = preset;
  if (preset == SensorPreset::Custom) return;
  s = SensorParams{};
  s.preset = preset;
  if (preset == SensorPreset::Ideal) return;
  // Both: PX4 EKF2's inertial noise figures (EKF2_ACC_NOISE 0.35 m/s^2, EKF2_ACC_B_NOISE
  // 0.003 m/s^3) and a calibrated IMU's residual turn-on biases (docs/estimation.md).
  s.accelSigma = 0.35;
  s.accelBiasSigma = 0.05;
  s.accelBiasWalk = 0.003;
  s.gyroBiasSigma = 0.005;
  if (preset == SensorPreset::Rtk) {
    // RTK-grade fixes every sample, an attitude reference of 5 mrad, a tactical gyro.
    s.positionSigma = 0.02;
    s.velocitySigma = 0.05;
    s.attitudeSigma = 0.005;
    s.rateSigma = 0.01;
  } else {
    // PX4 EKF2's defaults: EKF2_GPS_P_NOISE 0.5 m, EKF2_GPS_V_NOISE 0.3 m/s, EKF2_GYR_NOISE
    // 0.015 rad/s; a 10 mrad attitude reference; fixes at a GNSS receiver's usual 5 Hz.
    s.positionSigma = 0.5;
    s.velocitySigma = 0.3;
    s.attitudeSigma = 0.01;
    s.rateSigma = 0.015;
    s.fixRate = 5.0;
  }
}

Vec3 Gust::at(double t) const {
  if (!(duration > 0.0) || t < start || t > start + duration) return Vec3::Zero();
  constexpr double kTwoPi = 6.283185307179586476925;
  return 0.5 * (1.0 - std::cos(kTwoPi * (t - start) / duration)) * amplitude;
}

TurbulenceAxes turbulenceAxes(const WindParams& wind) {
  TurbulenceAxes axes;
  if (wind.turbulence == TurbulenceLevel::None) return axes;
  if (wind.turbulence == TurbulenceLevel::Explicit) {
    axes.sigma = wind.sigma;
    axes.length = wind.length;
    return axes;
  }
  constexpr double kFoot = 0.3048, kKnot = 0.514444;
  const double w20 = wind.turbulence == TurbulenceLevel::Light ? 15.0 : wind.turbulence == TurbulenceLevel::Moderate ? 30.0 : 45.0;
  const double h = std::clamp(wind.altitude / kFoot, 10.0, 1000.0);
  const double sigmaW = 0.1 * w20 * kKnot;
  const double base = 0.177 + 0.000823 * h;
  const double sigmaU = sigmaW / std::pow(base, 0.4);
  const double lengthU = h / std::pow(base, 1.2) * kFoot;
  axes.sigma = Vec3(sigmaU, sigmaU, sigmaW);
  axes.length = Vec3(lengthU, lengthU, h * kFoot);
  return axes;
}

WindField::WindField(const WindParams& wind, double airspeed, double sampleTime, std::uint64_t seed)
    : params_(wind), rng_(seed, RandomStream::Turbulence) {
  const TurbulenceAxes t = turbulenceAxes(wind);
  turbulent_ = t.sigma.maxCoeff() > 0.0;
  if (!turbulent_) return;
  const double V = std::max(1.0, airspeed);
  u_ = DrydenFilter(DrydenForm::Longitudinal, t.sigma.x(), t.length.x(), V, sampleTime);
  v_ = DrydenFilter(DrydenForm::Transverse, t.sigma.y(), t.length.y(), V, sampleTime);
  w_ = DrydenFilter(DrydenForm::Transverse, t.sigma.z(), t.length.z(), V, sampleTime);
  u_.start(rng_);
  v_.start(rng_);
  w_.start(rng_);
  // Longitudinal along the horizontal mean wind (e1 in calm air), vertical along e3.
  Vec3 along(wind.mean.x(), wind.mean.y(), 0.0);
  along = along.norm() > 1e-9 ? along.normalized() : Vec3::UnitX();
  axes_.col(0) = along;
  axes_.col(1) = Vec3::UnitZ().cross(along);
  axes_.col(2) = Vec3::UnitZ();
}

Vec3 WindField::next(double t) {
  Vec3 wind = params_.mean;
  if (turbulent_) {
    const double u = u_.step(rng_), v = v_.step(rng_), w = w_.step(rng_);
    wind += axes_ * Vec3(u, v, w);
  }
  for (const Gust& g : params_.gusts) wind += g.at(t);
  return wind;
}

VehicleState measureState(const VehicleState& truth, const SensorParams& s, Rng& rng) {
  VehicleState m = truth;
  if (!s.any()) return m;
  // Always four draws, so the stream's position does not depend on which sigmas are zero.
  const Vec3 np = rng.normal3(), nv = rng.normal3(), na = rng.normal3(), nr = rng.normal3();
  m.position += s.positionSigma * np;
  m.velocity += s.velocitySigma * nv;
  m.attitude = truth.attitude * expSO3(s.attitudeSigma * na);
  m.angularVelocity += s.rateSigma * nr;
  return m;
}

VehicleParams controllerVehicle(const VehicleParams& plant, const ModelErrorParams& e, Rng& rng) {
  VehicleParams believed = plant;
  const double massSign = rng.sign();
  const Vec3 inertiaSign(rng.sign(), rng.sign(), rng.sign());
  if (e.sign == ModelErrorSign::Fixed) {
    believed.mass = plant.mass * (1.0 + e.mass);
    believed.inertia = plant.inertia.cwiseProduct(Vec3::Ones() + e.inertia);
  } else {
    believed.mass = plant.mass * (1.0 + massSign * std::abs(e.mass));
    believed.inertia = plant.inertia.cwiseProduct(Vec3::Ones() + inertiaSign.cwiseProduct(e.inertia.cwiseAbs()));
  }
  return believed;
}

}  // namespace mpc
