// The attitude loop's lag as the position MPC's predictions see it: the lag time of the
// filtered model, and the maps of a known input sequence (the measured lag d of eq. (7), held or
// decaying, and the disturbance estimate) composed over the periods, cached until the settings
// change.
#include "core/control/position_mpc.hpp"
#include "core/control/position_mpc_problem.hpp"

#include <cmath>
#include <utility>

namespace mpc {

Vec3 filteredLagTime(const PositionMpcParams& params, double attitudeLagTime) {
  if (params.lagModel != LagModel::Filtered || !(attitudeLagTime > 0.0)) return Vec3::Zero();
  return Vec3(attitudeLagTime, attitudeLagTime, 0.0);
}

Vec3 PositionMpc::modelLagTime() const { return filteredLagTime(params_, attitudeLagTime_); }

void PositionMpc::setAttitudeLagTime(double seconds, double periodShare) {
  const bool changed = seconds != attitudeLagTime_ || periodShare != attitudeLagShare_;
  attitudeLagTime_ = seconds;
  attitudeLagShare_ = periodShare;
  if (changed && params_.lagModel == LagModel::Filtered) setParams(params_);
}

Vec3 PositionMpc::feedForward(double t, const PolylineReference& reference) const {
  return (vehicle_.mass / params_.k1) * reference.at(t).acceleration;
}

PositionMpc::FilteredStart PositionMpc::filteredStart(double t, const PolylineReference& reference,
                                                      const Vec3& lag) const {
  FilteredStart f;
  // The error model (eq. 7) takes m a_d as realised at once; through the filter it is Phi f, and
  // the filter's start carries the one sent with the last command.
  const int Pp = model_.steps();
  Eigen::VectorXd ahead(3 * Pp);
  for (int i = 0; i < Pp; ++i) ahead.segment<3>(3 * i) = feedForward(t + i * sampleTime_, reference);
  f.feedForwardLag = model_.realisedInputs(ahead) - ahead;
  f.start.head<2>() = filterState_.head<2>();
  if (lag.allFinite()) f.residual.head<2>() = (lastU_ + lag + lastFeedForward_ - filterState_).head<2>();
  return f;
}

void PositionMpc::addFilteredTerms(const FilteredStart& f, Eigen::VectorXd& linear, Vec6& firstOffset) {
  Problem& pb = *problem_;
  Eigen::VectorXd* nodes = pb.mode == AvoidanceMode::Penalty ? &pb.nodeOffsets : nullptr;
  model_.addRealisedSequence(f.feedForwardLag, linear, pb.endOffsets, nodes);
  firstOffset.noalias() += model_.Bd() * f.feedForwardLag.head<3>();
  if (f.residual.isZero(0.0)) return;
  const LagMaps& maps = residualMaps();
  linear.noalias() += maps.cost * f.residual;
  pb.endOffsets.noalias() += maps.end * f.residual;
  if (nodes) nodes->noalias() += maps.node * f.residual;
  firstOffset.noalias() += maps.factors(0) * (model_.Bd() * f.residual);
}

Vec6 PositionMpc::filteredContraction(const FilteredStart& f, int remaining) {
  Vec6 X = model_.realisedContraction(remaining, f.feedForwardLag);
  if (!f.residual.isZero(0.0)) X.noalias() += residualMaps().contraction[remaining] * f.residual;
  return X;
}

void PositionMpc::advanceFilter(double t, const PolylineReference& reference, const Vec3& u) {
  // z_{k+1} = rho z_k + (1 - rho) (u_k + f_k): the filter of position_mpc_model.cpp at the samples.
  lastFeedForward_ = feedForward(t, reference);
  const double rho = std::exp(-sampleTime_ / attitudeLagTime_);
  filterState_.head<2>() = rho * filterState_.head<2>() + (1.0 - rho) * (u + lastFeedForward_).head<2>();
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

namespace {

// The mean of exp(-rate t) over each period i of Ts (all 1 at rate 0).
Eigen::VectorXd decayFactors(int Pp, double rate, double Ts) {
  const double r = rate * Ts;
  Eigen::VectorXd factors = Eigen::VectorXd::Ones(Pp);
  if (r > 0.0)
    for (int i = 0; i < Pp; ++i) factors(i) = (std::exp(-r * i) - std::exp(-r * (i + 1))) / r;
  return factors;
}

}  // namespace

const PositionMpc::LagMaps& PositionMpc::lagMaps() {
  if (lagMaps_.valid) return lagMaps_;
  // Filtered: the realised input's share of its start, the mean of exp(-t / lag time) over each
  // period (the complement of the filter's rows, position_mpc_model.cpp). Decaying: the mean of
  // d exp(-lambda tau) over period i.
  const double rate = model_.lagTime().isZero(0.0) ? lagDecayRate_ : 1.0 / attitudeLagTime_;
  lagMaps_.factors = decayFactors(model_.steps(), params_.lagModel == LagModel::Held ? 0.0 : rate, sampleTime_);
  if (!model_.lagTime().isZero(0.0) && model_.lagShare() > 0.0) {
    // The filter's start, with the loop's own mean share of a new command: c rho^i, c = 1 - share.
    const double rho = std::exp(-sampleTime_ / attitudeLagTime_);
    for (int i = 0; i < model_.steps(); ++i) lagMaps_.factors(i) = (1.0 - model_.lagShare()) * std::pow(rho, i);
  }
  composeMaps(lagMaps_, false);
  return lagMaps_;
}

const PositionMpc::LagMaps& PositionMpc::residualMaps() {
  if (residualMaps_.valid) return residualMaps_;
  // What the filter misses of the measured lag fades as the decaying model lets d fade.
  residualMaps_.factors = decayFactors(model_.steps(), lagDecayRate_, sampleTime_);
  composeMaps(residualMaps_, false);
  return residualMaps_;
}

}  // namespace mpc
