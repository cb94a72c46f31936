#include "core/control/attitude_lag.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/control/attitude_mpc.hpp"
#include "core/plant/so3.hpp"

namespace mpc {

namespace {
constexpr int kSubsteps = 10;  // per sample, as the plant's integration
constexpr double kSlowest = 0.999;  // of the step left after a sample: taken as this
}  // namespace

AttitudeLagFit fitAttitudeLag(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime, double tilt) {
  AttitudeMpc mpc(vehicle, params, sampleTime);
  const Mat3 Rd = expSO3(Vec3(tilt, 0.0, 0.0));
  VehicleState state;
  const double hover = vehicle.mass * vehicle.gravity;
  const double h = sampleTime / kSubsteps;
  // The thrust direction's error along the step's, (R - Rd) e3 . (I - Rd) e3 / |(I - Rd) e3|^2.
  const Vec3 initial = (Mat3::Identity() - Rd) * Vec3::UnitZ();
  const auto error = [&](const Mat3& R) { return ((R - Rd) * Vec3::UnitZ()).dot(initial) / initial.squaredNorm(); };
  // The step's sample, with Rd's rate and acceleration by backward differences as the simulation takes them.
  const Vec3 omegaD = logSO3(Rd) / sampleTime, omegaDotD = omegaD / sampleTime;
  const AttitudeMpcResult att = mpc.solve(state.attitude, state.angularVelocity, Rd, omegaD, omegaDotD);
  Vec3 torque = att.gamma + omegaD.cross(vehicle.inertia.cwiseProduct(omegaD)) + vehicle.inertia.cwiseProduct(omegaDotD);
  if (!torque.allFinite()) torque.setZero();
  // The realised share 1 - error over the period, by the trapezoid rule on the sub-steps (0 at the step).
  double realisedSum = 0.0, left = 1.0;
  for (int i = 0; i < kSubsteps; ++i) {
    state = integratePlant(vehicle, state, hover, torque, h, 1);
    const double previous = left;
    left = error(state.attitude);
    realisedSum += 1.0 - 0.5 * (previous + left);
  }
  // The first-order lag whose realised input is as far along at the next sample, where the next
  // plan starts from it: exp(-Ts / tau) = the error left.
  AttitudeLagFit fit;
  if (!(left > 0.0)) return fit;
  fit.time = left >= kSlowest ? -sampleTime / std::log(kSlowest) : -sampleTime / std::log(left);
  const double mean = realisedSum / kSubsteps;
  if (mean > 0.0 && mean < 1.0) fit.periodShare = mean;
  if (fit.periodShare == 0.0) return fit;
  // The periods after, Rd held: its rate 0, its acceleration the backward difference.
  const double rho = std::exp(-sampleTime / fit.time), c = 1.0 - fit.periodShare;
  Vec3 previousOmegaD = omegaD;
  for (int k = 1; k <= kOvershootPeriods; ++k) {
    const Vec3 heldDot = -previousOmegaD / sampleTime;
    previousOmegaD.setZero();
    const AttitudeMpcResult next = mpc.solve(state.attitude, state.angularVelocity, Rd, Vec3::Zero(), heldDot);
    Vec3 applied = next.gamma + vehicle.inertia.cwiseProduct(heldDot);
    if (!applied.allFinite()) applied.setZero();
    double sum = 0.0;
    for (int i = 0; i < kSubsteps; ++i) {
      state = integratePlant(vehicle, state, hover, applied, h, 1);
      const double previous = left;
      left = error(state.attitude);
      sum += 1.0 - 0.5 * (previous + left);
    }
    fit.periodOvershoot[k - 1] = sum / kSubsteps - (1.0 - c * std::pow(rho, k));
    fit.sampleOvershoot[k - 1] = (1.0 - left) - (1.0 - std::pow(rho, k + 1));
  }
  return fit;
}

double attitudeLagTime(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime, double tilt) {
  return fitAttitudeLag(vehicle, params, sampleTime, tilt).time;
}

Vec3 attitudeTurnPerPeriod(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime) {
  const Vec3 gamma = params.gammaMax.cwiseAbs().cwiseMin(params.gammaMin.cwiseAbs());
  const double turn = std::min(gamma(0) / vehicle.inertia(0), gamma(1) / vehicle.inertia(1)) * sampleTime * sampleTime;
  return Vec3(turn, turn, std::numeric_limits<double>::infinity());
}

}  // namespace mpc
