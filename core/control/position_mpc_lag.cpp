// The attitude loop's lag as the position MPC's predictions see it: the lag time of the
// filtered model, and the maps of a known input sequence (the measured lag d of eq. (7), held or
// decaying, and the disturbance estimate) composed over the periods, cached until the settings
// change; and each sample's exogenous offsets, which those sequences feed.
#include "core/control/position_mpc.hpp"
#include "core/control/position_mpc_problem.hpp"
#include "core/control/position_mpc_sample.hpp"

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
  // The loop's overshoot of the steps sent in the last periods, which the filter has not: known
  // over the horizon's first periods, and the part of the measured residual it accounts for.
  Vec3 explained = Vec3::Zero();
  for (size_t m = 0; m < pastSteps_.size(); ++m) {
    if (m > 0) explained += sampleOvershoot_[m - 1] * pastSteps_[m];
    for (size_t i = 0; m + i < periodOvershoot_.size() && static_cast<int>(i) < Pp; ++i)
      f.feedForwardLag.segment<2>(3 * static_cast<int>(i)) += periodOvershoot_[m + i] * pastSteps_[m].head<2>();
  }
  if (lag.allFinite()) f.residual.head<2>() = (lastU_ + lag + lastFeedForward_ - filterState_ - explained).head<2>();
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
  if (!pastSteps_.empty()) {
    for (size_t m = pastSteps_.size() - 1; m > 0; --m) pastSteps_[m] = pastSteps_[m - 1];
    pastSteps_[0] = u + lastFeedForward_ - lastSent_;
  }
  lastSent_ = u + lastFeedForward_;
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
    // The filter's start, with the loop's own mean share of a new command (the horizontal axes').
    for (int i = 0; i < model_.steps(); ++i) lagMaps_.factors(i) = model_.startShare(0, i);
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

void PositionMpc::exogenousOffsets(Sample& s, double t, const PolylineReference& reference, const Vec3& lag) {
  const int n = s.n, Pp = s.Pp;
  const double Ts = sampleTime_;
  Problem& pb = *problem_;
  // Where the reference velocity changes within the horizon by more than the feed-forward m a_d
  // (taken at each sample and held over its period) accounts for, the error state jumps by
  // [0; -(m/k1) dvd]: a known exogenous input of the model (the v-dot-d of eq. 7), so the plan
  // anticipates it. Jumps are placed at the sample that follows them. For the constant profile
  // these are its corners and its stop; for the smooth one they are the feed-forward's
  // second-order residual.
  s.offsets.assign(Pp + 1, Vec6::Zero());
  Vec6 firstJump = Vec6::Zero();
  {
    ReferenceSample previous = reference.at(t);
    for (int i = 1; i <= Pp; ++i) {
      const ReferenceSample next = reference.at(t + i * Ts);
      Vec6 jump = Vec6::Zero();
      jump.tail<3>() = -(vehicle_.mass / params_.k1) * (next.velocity - previous.velocity - Ts * previous.acceleration);
      s.anyOffset = s.anyOffset || !jump.isZero(0.0);
      if (i == 1) firstJump = jump;
      s.offsets[i] = model_.Ad() * s.offsets[i - 1] + jump;
      previous = next;
    }
  }
  s.linear = Eigen::VectorXd::Zero(n);
  pb.endOffsets = Eigen::VectorXd::Zero(3 * Pp);
  pb.nodeOffsets = Eigen::VectorXd::Zero(9 * Pp);
  if (s.anyOffset) {
    for (int i = 0; i < Pp; ++i) {
      if (!s.offsets[i].isZero(0.0)) model_.addPeriodOffsetTerm(i, s.offsets[i], s.linear);
      pb.endOffsets.segment<3>(3 * i) = s.offsets[i + 1].head<3>();
      for (int q = 0; q < 3 && pb.mode == AvoidanceMode::Penalty; ++q) {
        const double tau = model_.nodeTimes()[3 * i + q] - i * Ts;
        pb.nodeOffsets.segment<3>(3 * (3 * i + q)) = ((Mat6::Identity() + model_.A() * tau) * s.offsets[i]).head<3>();
      }
    }
  }
  // The attitude lag enters the error model as an input beside u: X' = A X + B (u + d). As a known
  // sequence D it shifts every predicted state by the maps of U applied to D, and the tracking
  // part of the cost (not the S-term, which weighs u alone) couples U to it.
  s.firstOffset = firstJump;
  // Filtered: the known sequence is the filter's own state, fading as the filter takes over from it
  // (the commands' own lag is in the model's maps); the feed-forward's lag and what the filter
  // misses of the measured realised input are known sequences of their own (filteredStart).
  Vec3 known = lag;
  const bool lagged = !model_.lagTime().isZero(0.0);
  if (lagged) {
    s.filtered = filteredStart(t, reference, lag);
    if (lag.allFinite()) known.head<2>() = s.filtered.start.head<2>();
    addFilteredTerms(s.filtered, s.linear, s.firstOffset);
    s.anyOffset = true;
  }
  s.haveLag = params_.lagModel != LagModel::None && known.allFinite() && !known.isZero(0.0);
  if (s.haveLag) {
    const LagMaps& maps = lagMaps();
    s.lag = known;
    s.linear.noalias() += maps.cost * known;
    pb.endOffsets.noalias() += maps.end * known;
    // The quadrature nodes' positions enter the penalty terms only.
    if (pb.mode == AvoidanceMode::Penalty) pb.nodeOffsets.noalias() += maps.node * known;
    s.firstOffset.noalias() += maps.factors(0) * (model_.Bd() * known);
    s.anyOffset = true;
  }
  // A disturbance estimate enters the same way, held over the horizon.
  if (s.haveDisturbance) {
    const LagMaps& maps = disturbanceMaps();
    s.linear.noalias() += maps.cost * s.disturbance;
    pb.endOffsets.noalias() += maps.end * s.disturbance;
    if (pb.mode == AvoidanceMode::Penalty) pb.nodeOffsets.noalias() += maps.node * s.disturbance;
    s.firstOffset.noalias() += model_.Bd() * s.disturbance;
    s.anyOffset = true;
  }
  pb.linearTerm.noalias() = model_.whiteLinear() * pb.X0;
  if (s.anyOffset) pb.linearTerm += model_.whiteningTransposedTimes(s.linear);
}

}  // namespace mpc
