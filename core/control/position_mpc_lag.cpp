// The attitude loop's lag as the position MPC's predictions see it: the lag time of the
// filtered model, and the maps of a known input sequence (the measured lag d of eq. (7), held or
// decaying, and the disturbance estimate) composed over the periods, cached until the settings
// change.
#include "core/control/position_mpc.hpp"

#include <cmath>
#include <utility>

namespace mpc {

Vec3 PositionMpc::modelLagTime() const {
  if (params_.lagModel != LagModel::Filtered || !(attitudeLagTime_ > 0.0)) return Vec3::Zero();
  return Vec3(attitudeLagTime_, attitudeLagTime_, 0.0);
}

void PositionMpc::setAttitudeLagTime(double seconds) {
  const bool changed = seconds != attitudeLagTime_;
  attitudeLagTime_ = seconds;
  if (changed && params_.lagModel == LagModel::Filtered) setParams(params_);
}

const PositionMpc::LagMaps& PositionMpc::disturbanceMaps() {
  if (disturbanceMaps_.valid) return disturbanceMaps_;
  disturbanceMaps_.factors = Eigen::VectorXd::Ones(model_.steps());
  composeMaps(disturbanceMaps_, true);
  return disturbanceMaps_;
}

void PositionMpc::composeMaps(LagMaps& maps, bool inputWeight) const {
  PositionMpcModel::PeriodComposition composed = model_.composeOverPeriods(maps.factors, inputWeight);
  maps.cost = std::move(composed.cost);
  maps.end = std::move(composed.end);
  maps.node = std::move(composed.node);
  maps.contraction = std::move(composed.contraction);
  maps.valid = true;
}

const PositionMpc::LagMaps& PositionMpc::lagMaps() {
  if (lagMaps_.valid) return lagMaps_;
  const int Pp = model_.steps();
  // Filtered: the realised input's share of its start, the mean of exp(-t / lag time) over each
  // period (the complement of the filter's rows, position_mpc_model.cpp).
  const double rate = model_.lagTime().isZero(0.0) ? lagDecayRate_ : 1.0 / attitudeLagTime_;
  const double r = rate * sampleTime_;
  lagMaps_.factors.resize(Pp);
  // Decaying: the mean of d exp(-lambda tau) over period i.
  for (int i = 0; i < Pp; ++i)
    lagMaps_.factors(i) = params_.lagModel == LagModel::Held || r <= 0.0 ? 1.0
                                                                        : (std::exp(-r * i) - std::exp(-r * (i + 1))) / r;
  composeMaps(lagMaps_, false);
  return lagMaps_;
}

}  // namespace mpc
