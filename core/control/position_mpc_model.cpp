#include "core/control/position_mpc.hpp"

#include <cmath>
#include <utility>

namespace mpc {
namespace {

constexpr double kGaussNodes[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};  // sqrt(3/5)
constexpr double kGaussWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using AxisEntries = Eigen::Map<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, 3>>;

// States (x, y, z, vx, vy, vz) and controls (u0x, u0y, u0z, u1x, ...) both interleave the three
// axes with stride 3, and so do the rows of the stacked position maps. The entries of `full` that
// couple axis `axis` with itself are therefore rows and columns axis, axis + 3, axis + 6, ...
AxisEntries axisEntries(Eigen::MatrixXd& full, int axis) {
  const Eigen::Index rows = full.rows();
  return AxisEntries(full.data() + axis * (rows + 1), rows / 3, full.cols() / 3,
                     Eigen::Stride<Eigen::Dynamic, 3>(3 * rows, 3));
}

// c below: the weight of the realised input at a period's start in that period's mean.
double lagStartWeight(double Ts, double tau, double share) {
  return share > 0.0 ? 1.0 - share : (1.0 - std::exp(-Ts / tau)) * tau / Ts;
}

// The realised input of a first-order lag with time constant tau, averaged over each period, as
// a map of the commands from a realised input of zero: z_{i+1} = rho z_i + (1 - rho) u_i at the
// sample instants, mean over period i (1 - c) u_i + c z_i, rho = exp(-Ts / tau), c = 1 - share
// (`share` the loop's own mean share of a new command over its period, fitAttitudeLag; 0: the
// exponential's, c = (1 - rho) tau / Ts). Lower triangular, Toeplitz; its rows sum to 1 - c rho^i,
// the rest being the share of the realised input at the start, which the lag's known sequence carries.
Eigen::MatrixXd inputLagFilter(int n, double Ts, double tau, double share) {
  const double rho = std::exp(-Ts / tau), c = lagStartWeight(Ts, tau, share);
  Eigen::MatrixXd filter = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    filter(i, i) = 1.0 - c;
    for (int j = 0; j < i; ++j) filter(i, j) = c * std::pow(rho, i - 1 - j) * (1.0 - rho);
  }
  return filter;
}

// One axis of the model: its states (p, v), its controls u_0..u_{P-1}, and every map of
// PositionMpcModel restricted to them, with the same meaning and the same construction.
struct AxisModel {
  Eigen::MatrixXd H, Hq, F, Lt, T, whiteLinear, endMap, endFree, nodeMap, nodeFree, endMapWhite;
  std::vector<Eigen::MatrixXd> contractionMap, contractionMapWhite, periodLinear;
  // With an input lag: the maps of the realised input (for known input sequences) and the
  // realised input's map of the commands; all empty without a lag.
  Eigen::MatrixXd realisedHq, realisedEnd, realisedNode, filter;
  std::vector<Eigen::MatrixXd> realisedContraction;

  AxisModel(int steps, double c, double Ts, double positionWeight, double velocityWeight, double inputWeight,
            double lagTime, double lagShare) {
    const int n = steps;
    Mat2 A;
    A << -c, c, -c, c;
    const Vec2 B(0.0, 1.0);
    const Mat2 I2 = Mat2::Identity();
    // A^2 = 0, so exp(A s) = I + A s and the ZOH input map is (s I + A s^2 / 2) B, exactly.
    const Mat2 Ad = I2 + A * Ts;
    const Vec2 Bd = (Ts * I2 + 0.5 * Ts * Ts * A) * B;
    const Eigen::DiagonalMatrix<double, 2> Q(positionWeight, velocityWeight);
    H = Eigen::MatrixXd::Zero(n, n);
    F = Eigen::MatrixXd::Zero(n, 2);
    endMap = Eigen::MatrixXd::Zero(steps, n);
    endFree = Eigen::MatrixXd::Zero(steps, 2);
    nodeMap = Eigen::MatrixXd::Zero(3 * steps, n);
    nodeFree = Eigen::MatrixXd::Zero(3 * steps, 2);
    contractionMap.assign(steps + 1, Eigen::MatrixXd::Zero(2, n));
    periodLinear.assign(steps, Eigen::MatrixXd::Zero(n, 2));
    // X_i = Phi X0 + Gamma U. Controls of later periods do not act on period i, so only the
    // first i + 1 columns of Gamma and G are nonzero there, and every product runs on those.
    Mat2 Phi = I2;
    Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(2, n);
    Eigen::MatrixXd G(2, n), QG(2, n);
    for (int i = 0; i < steps; ++i) {
      const int cols = i + 1;
      for (int q = 0; q < 3; ++q) {
        const double s = 0.5 * Ts * (1.0 + kGaussNodes[q]);
        const double w = 0.5 * Ts * kGaussWeights[q];
        const Mat2 flow = I2 + A * s;
        const Mat2 P = flow * Phi;
        auto Gc = G.leftCols(cols);
        Gc.noalias() = flow * Gamma.leftCols(cols);
        Gc.col(i) += (s * I2 + 0.5 * s * s * A) * B;
        auto QGc = QG.leftCols(cols);
        QGc.noalias() = w * (Q * Gc);
        H.topLeftCorner(cols, cols).noalias() += Gc.transpose() * QGc;
        F.topRows(cols).noalias() += QGc.transpose() * P;
        periodLinear[i].topRows(cols).noalias() += QGc.transpose() * flow;
        const int node = 3 * i + q;
        nodeMap.row(node).head(cols) = Gc.row(0);
        nodeFree.row(node) = P.row(0);
      }
      Phi = Ad * Phi;
      Gamma.leftCols(cols) = (Ad * Gamma.leftCols(cols)).eval();
      Gamma.col(i) += Bd;
      endMap.row(i).head(cols) = Gamma.row(0).head(cols);
      endFree.row(i) = Phi.row(0);
      contractionMap[i + 1] = Gamma;
    }
    Hq = H;
    if (lagTime > 0.0) {
      // Every map of the commands is the realised input's map composed with the filter.
      realisedEnd = endMap;
      realisedNode = nodeMap;
      realisedContraction = contractionMap;
      filter = inputLagFilter(n, Ts, lagTime, lagShare);
      const auto lower = filter.triangularView<Eigen::Lower>();
      realisedHq = filter.transpose() * Hq;
      Hq = (realisedHq * lower).eval();
      F = (filter.transpose() * F).eval();
      for (Eigen::MatrixXd& map : periodLinear) map = (filter.transpose() * map).eval();
      endMap = (endMap * lower).eval();
      nodeMap = (nodeMap * lower).eval();
      for (Eigen::MatrixXd& map : contractionMap) map = (map * lower).eval();
    }
    H = Hq;
    H.diagonal().array() += Ts * inputWeight;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    Lt = llt.matrixU();
    T = llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));
    // T is upper triangular: its products need only its upper half.
    const auto Tu = T.triangularView<Eigen::Upper>();
    whiteLinear = T.transpose().triangularView<Eigen::Lower>() * F;
    endMapWhite = endMap * Tu;
    contractionMapWhite.resize(contractionMap.size());
    for (size_t r = 0; r < contractionMap.size(); ++r) contractionMapWhite[r] = contractionMap[r] * Tu;
  }
};

}  // namespace

PositionMpcModel::PositionMpcModel(double mass, const PositionMpcParams& params, double sampleTime, const Vec3& lagTime,
                                   double lagShare)
    : steps_(horizonSteps(params.horizon, sampleTime)), sampleTime_(sampleTime), lagTime_(lagTime), lagShare_(lagShare) {
  const int n = size();
  const double c = params.k1 / mass;
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  A_.setZero();
  A_.topLeftCorner<3, 3>() = -c * I3;
  A_.topRightCorner<3, 3>() = c * I3;
  A_.bottomLeftCorner<3, 3>() = -c * I3;
  A_.bottomRightCorner<3, 3>() = c * I3;
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.bottomRows<3>() = I3;
  const double Ts = sampleTime;
  Ad_ = Mat6::Identity() + A_ * Ts;
  Bd_ = (Ts * Mat6::Identity() + 0.5 * Ts * Ts * A_) * B;

  // The free response and the constant cost need no controls: built on the whole state.
  const Mat6 Q = params.Q.asDiagonal();
  C0_.setZero();
  contractionFree_.assign(steps_ + 1, Mat6::Identity());
  nodeTimes_.clear();
  nodeWeights_.clear();
  Mat6 Phi = Mat6::Identity();
  for (int i = 0; i < steps_; ++i) {
    for (int q = 0; q < 3; ++q) {
      const double s = 0.5 * Ts * (1.0 + kGaussNodes[q]);
      const double w = 0.5 * Ts * kGaussWeights[q];
      const Mat6 P = (Mat6::Identity() + A_ * s) * Phi;
      C0_.noalias() += w * P.transpose() * Q * P;
      nodeTimes_.push_back(i * Ts + s);
      nodeWeights_.push_back(w);
    }
    Phi = Ad_ * Phi;
    contractionFree_[i + 1] = Phi;
  }

  // The axes do not interact: A and B act on each axis alike and Q1 and S1 are diagonal, so every
  // map below is block-diagonal in the axes. Each axis is built on its own 2 states and Pp controls
  // (a ninth of the dense work of the whole, most of a short run's start-up); the maps used at
  // every sample are placed into interleaved matrices, whose entries coupling two axes are exactly
  // zero, and the others stay with their axis.
  T_ = Eigen::MatrixXd::Zero(n, n);
  whiteLinear_ = Eigen::MatrixXd::Zero(n, 6);
  endFree_ = Eigen::MatrixXd::Zero(3 * steps_, 6);
  endMapWhite_ = Eigen::MatrixXd::Zero(3 * steps_, n);
  nodeFree_ = Eigen::MatrixXd::Zero(9 * steps_, 6);
  contractionMapWhite_.assign(steps_ + 1, Eigen::MatrixXd::Zero(6, n));
  for (int axis = 0; axis < 3; ++axis) {
    AxisModel part(steps_, c, Ts, params.Q(axis), params.Q(3 + axis), params.S(axis), lagTime(axis), lagShare);
    const std::pair<Eigen::MatrixXd*, const Eigen::MatrixXd*> maps[] = {
        {&T_, &part.T},           {&whiteLinear_, &part.whiteLinear}, {&endFree_, &part.endFree},
        {&endMapWhite_, &part.endMapWhite}, {&nodeFree_, &part.nodeFree}};
    for (const auto& [whole, own] : maps) axisEntries(*whole, axis) = *own;
    for (int r = 0; r <= steps_; ++r) axisEntries(contractionMapWhite_[r], axis) = part.contractionMapWhite[r];
    AxisMaps& kept = axes_[axis];
    kept.H = std::move(part.H);
    kept.Hq = std::move(part.Hq);
    kept.F = std::move(part.F);
    kept.T = std::move(part.T);
    kept.Lt = std::move(part.Lt);
    kept.endMap = std::move(part.endMap);
    kept.nodeMap = std::move(part.nodeMap);
    kept.contractionMap = std::move(part.contractionMap);
    kept.periodLinear = std::move(part.periodLinear);
    kept.realisedHq = std::move(part.realisedHq);
    kept.realisedEnd = std::move(part.realisedEnd);
    kept.realisedNode = std::move(part.realisedNode);
    kept.realisedContraction = std::move(part.realisedContraction);
    kept.filter = std::move(part.filter);
  }
  commandChangesWhite_ = Eigen::MatrixXd::Zero(n, n);
  for (int i = 3; i < n; ++i) commandChangesWhite_.row(i) = T_.row(i) - T_.row(i - 3);
}

void PositionMpcModel::prepareQuadratureNodes() {
  if (nodeMapWhite_.rows() == 9 * steps_) return;
  nodeMapWhite_ = Eigen::MatrixXd::Zero(9 * steps_, size());
  for (int axis = 0; axis < 3; ++axis)
    axisEntries(nodeMapWhite_, axis) = axes_[axis].nodeMap * axes_[axis].T.triangularView<Eigen::Upper>();
}

namespace {

// The interleaved matrix (rows x cols) whose entries of each axis are `part(axis)`.
template <class Part>
Eigen::MatrixXd interleaved(Eigen::Index rows, Eigen::Index cols, Part&& part) {
  Eigen::MatrixXd whole = Eigen::MatrixXd::Zero(rows, cols);
  for (int axis = 0; axis < 3; ++axis) axisEntries(whole, axis) = part(axis);
  return whole;
}

}  // namespace

Eigen::MatrixXd PositionMpcModel::endPositionMap() const {
  return interleaved(3 * steps_, size(), [&](int axis) -> const Eigen::MatrixXd& { return axes_[axis].endMap; });
}

Eigen::MatrixXd PositionMpcModel::nodePositionMap() const {
  return interleaved(9 * steps_, size(), [&](int axis) -> const Eigen::MatrixXd& { return axes_[axis].nodeMap; });
}

Eigen::MatrixXd PositionMpcModel::choleskyFactorTransposed() const {
  return interleaved(size(), size(), [&](int axis) -> const Eigen::MatrixXd& { return axes_[axis].Lt; });
}

Eigen::MatrixXd PositionMpcModel::contractionMap(int remaining) const {
  return interleaved(6, size(), [&](int axis) -> const Eigen::MatrixXd& { return axes_[axis].contractionMap[remaining]; });
}

Eigen::MatrixXd PositionMpcModel::periodLinear(int period) const {
  return interleaved(size(), 6, [&](int axis) -> const Eigen::MatrixXd& { return axes_[axis].periodLinear[period]; });
}

void PositionMpcModel::addPeriodOffsetTerm(int period, const Vec6& offset, Eigen::VectorXd& linear) const {
  // Period i's offset acts on the controls of periods 0..i only (the rows below are zero).
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector2d d(offset(axis), offset(3 + axis));
    const Eigen::MatrixXd& map = axes_[axis].periodLinear[period];
    for (int c = 0; c <= period; ++c) linear(3 * c + axis) += map.row(c).dot(d);
  }
}

Vec6 PositionMpcModel::contractionResponse(int remaining, const Eigen::VectorXd& U) const {
  const Eigen::VectorXd realised = lagTime_.isZero(0.0) ? U : realisedInputs(U, remaining);
  Vec6 X = Vec6::Zero();
  for (int i = 0; i < remaining; ++i) X = Ad_ * X + Bd_ * realised.segment<3>(3 * i);
  return X;
}

double PositionMpcModel::startShare(int axis, int period) const {
  if (!(lagTime_(axis) > 0.0)) return 0.0;
  return lagStartWeight(sampleTime_, lagTime_(axis), lagShare_) * std::pow(std::exp(-sampleTime_ / lagTime_(axis)), period);
}

Eigen::VectorXd PositionMpcModel::realisedInputs(const Eigen::VectorXd& U, int periods) const {
  // The filter's own recursion (inputLagFilter): O(Pp) a call where its dense product was O(Pp^2),
  // and the contraction check calls it at every evaluation.
  const int count = std::min(periods, steps_);
  Eigen::VectorXd out = U;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(lagTime_(axis) > 0.0)) continue;
    const double rho = std::exp(-sampleTime_ / lagTime_(axis)), c = lagStartWeight(sampleTime_, lagTime_(axis), lagShare_);
    double z = 0.0;
    for (int i = 0; i < count; ++i) {
      const double u = U(3 * i + axis);
      out(3 * i + axis) = (1.0 - c) * u + c * z;
      z = rho * z + (1.0 - rho) * u;
    }
  }
  return out;
}

void PositionMpcModel::addRealisedSequence(const Eigen::VectorXd& D, Eigen::VectorXd& linear, Eigen::VectorXd& endOffsets,
                                           Eigen::VectorXd* nodeOffsets) const {
  Eigen::VectorXd part(steps_);
  for (int axis = 0; axis < 3; ++axis) {
    const AxisMaps& maps = axes_[axis];
    if (maps.filter.size() == 0) continue;
    for (int c = 0; c < steps_; ++c) part(c) = D(3 * c + axis);
    const Eigen::VectorXd cost = maps.realisedHq * part, end = maps.realisedEnd * part;
    for (int c = 0; c < steps_; ++c) {
      linear(3 * c + axis) += cost(c);
      endOffsets(3 * c + axis) += end(c);
    }
    if (!nodeOffsets) continue;
    const Eigen::VectorXd node = maps.realisedNode * part;
    for (Eigen::Index r = 0; r < node.size(); ++r) (*nodeOffsets)(3 * r + axis) += node(r);
  }
}

Vec6 PositionMpcModel::realisedContraction(int remaining, const Eigen::VectorXd& D) const {
  Vec6 out = Vec6::Zero();
  Eigen::VectorXd part(steps_);
  for (int axis = 0; axis < 3; ++axis) {
    const AxisMaps& maps = axes_[axis];
    if (maps.filter.size() == 0) continue;
    for (int c = 0; c < steps_; ++c) part(c) = D(3 * c + axis);
    const Eigen::Vector2d state = maps.realisedContraction[remaining] * part;
    out(axis) = state(0);
    out(3 + axis) = state(1);
  }
  return out;
}

PositionMpcModel::PeriodComposition PositionMpcModel::composeOverPeriods(const Eigen::VectorXd& factors,
                                                                         bool inputWeight) const {
  // Composed, a map M of the interleaved controls gives sum_i f_i M(:, 3i..3i+2); on each axis's
  // entries that is the axis's map times f, in that axis's column.
  PeriodComposition out;
  out.cost = Eigen::MatrixXd::Zero(size(), 3);
  out.end = Eigen::MatrixXd::Zero(3 * steps_, 3);
  out.node = Eigen::MatrixXd::Zero(9 * steps_, 3);
  out.contraction.assign(steps_ + 1, Eigen::Matrix<double, 6, 3>::Zero());
  const auto place = [](const Eigen::VectorXd& values, int axis, auto& whole) {
    for (Eigen::Index r = 0; r < values.size(); ++r) whole(3 * r + axis, axis) = values(r);
  };
  for (int axis = 0; axis < 3; ++axis) {
    const AxisMaps& part = axes_[axis];
    // A known sequence is of realised input: on an axis with a lag, the realised input's maps.
    const bool lagged = part.filter.size() > 0;
    Eigen::VectorXd cost = (lagged ? part.realisedHq : part.Hq) * factors;
    if (inputWeight) cost += (part.H - part.Hq).diagonal().cwiseProduct(factors);
    place(cost, axis, out.cost);
    place((lagged ? part.realisedEnd : part.endMap) * factors, axis, out.end);
    place((lagged ? part.realisedNode : part.nodeMap) * factors, axis, out.node);
    for (int r = 0; r <= steps_; ++r)
      place((lagged ? part.realisedContraction[r] : part.contractionMap[r]) * factors, axis, out.contraction[r]);
  }
  return out;
}

namespace {

enum class Whitening { Transposed, Forward, Inverse };  // T' v, T v, T^-1 v = Lt v

// T is block-diagonal in the axes with the axes' blocks T.
Eigen::VectorXd axisWiseWhitening(const PositionMpcModel::AxisMaps (&axes)[3], const Eigen::VectorXd& v, Whitening which) {
  const Eigen::Index steps = axes[0].T.rows();
  Eigen::VectorXd out(v.size()), part(steps), image(steps);
  for (int axis = 0; axis < 3; ++axis) {
    for (Eigen::Index c = 0; c < steps; ++c) part(c) = v(3 * c + axis);
    // Dense products over the triangular blocks: at this size Eigen's triangular kernels cost
    // more in set-up than the zeros they skip.
    if (which == Whitening::Forward) image.noalias() = axes[axis].T * part;
    else if (which == Whitening::Inverse) image.noalias() = axes[axis].Lt * part;
    else image.noalias() = axes[axis].T.transpose() * part;
    for (Eigen::Index c = 0; c < steps; ++c) out(3 * c + axis) = image(c);
  }
  return out;
}

}  // namespace

Eigen::VectorXd PositionMpcModel::whiteningTransposedTimes(const Eigen::VectorXd& v) const {
  return axisWiseWhitening(axes_, v, Whitening::Transposed);
}

Eigen::VectorXd PositionMpcModel::unwhiten(const Eigen::VectorXd& w) const {
  return axisWiseWhitening(axes_, w, Whitening::Forward);
}

Eigen::VectorXd PositionMpcModel::whiten(const Eigen::VectorXd& U) const {
  return axisWiseWhitening(axes_, U, Whitening::Inverse);
}

Vec6 PositionMpcModel::predictState(const Vec6& X0, const Eigen::VectorXd& U, double tau) const {
  Vec6 X = X0;
  const double Ts = sampleTime_;
  int i = 0;
  for (; i < steps_ && (i + 1) * Ts <= tau; ++i) X = Ad_ * X + Bd_ * U.segment<3>(3 * i);
  const double s = tau - i * Ts;
  if (i >= steps_ || s <= 0.0) return X;
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.bottomRows<3>().setIdentity();
  return (Mat6::Identity() + A_ * s) * X + (s * Mat6::Identity() + 0.5 * s * s * A_) * B * U.segment<3>(3 * i);
}

double PositionMpcModel::trackingCost(const Eigen::Ref<const Eigen::VectorXd>& U, const Vec6& X0,
                                      double* gradient) const {
  // U' H U + 2 U' F X0 + X0' C0 X0, axis by axis for the first two terms.
  double value = X0.dot(C0_ * X0);
  Eigen::VectorXd u(steps_);
  for (int axis = 0; axis < 3; ++axis) {
    const AxisMaps& part = axes_[axis];
    for (int c = 0; c < steps_; ++c) u(c) = U(3 * c + axis);
    const Eigen::VectorXd linear = part.F * Eigen::Vector2d(X0(axis), X0(3 + axis));
    const Eigen::VectorXd half = part.H * u + linear;  // half the gradient
    value += u.dot(half) + u.dot(linear);
    if (gradient)
      for (int c = 0; c < steps_; ++c) gradient[3 * c + axis] = 2.0 * half(c);
  }
  return value;
}

// ---------------------------------------------------------------------------------------------

}  // namespace mpc
