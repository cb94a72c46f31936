#include "position_mpc.hpp"

namespace mpc {
namespace {

constexpr double kGaussNodes[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};  // sqrt(3/5)
constexpr double kGaussWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

}  // namespace

PositionMpcModel::PositionMpcModel(double mass, const PositionMpcParams& params, double sampleTime)
    : steps_(horizonSteps(params.horizon, sampleTime)), sampleTime_(sampleTime) {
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
  // A^2 = 0, so exp(A s) = I + A s and the ZOH input map is (s I + A s^2 / 2) B, exactly.
  Ad_ = Mat6::Identity() + A_ * Ts;
  Bd_ = (Ts * Mat6::Identity() + 0.5 * Ts * Ts * A_) * B;

  const Mat6 Q = params.Q.asDiagonal();
  H_ = Eigen::MatrixXd::Zero(n, n);
  F_ = Eigen::MatrixXd::Zero(n, 6);
  C0_.setZero();
  endMap_ = Eigen::MatrixXd::Zero(3 * steps_, n);
  endFree_ = Eigen::MatrixXd::Zero(3 * steps_, 6);
  nodeMap_ = Eigen::MatrixXd::Zero(9 * steps_, n);
  nodeFree_ = Eigen::MatrixXd::Zero(9 * steps_, 6);
  nodeTimes_.clear();
  nodeWeights_.clear();
  contractionFree_.assign(steps_ + 1, Mat6::Identity());
  contractionMap_.assign(steps_ + 1, Eigen::MatrixXd::Zero(6, n));

  periodLinear_.assign(steps_, Eigen::MatrixXd::Zero(n, 6));
  // X_i = Phi X0 + Gamma U. Controls of later periods do not act on period i, so only the first
  // 3 (i + 1) columns of Gamma and G are nonzero there: every product below runs on those,
  // a third of the dense work over the horizon (this is most of a short run's start-up).
  Mat6 Phi = Mat6::Identity();
  Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(6, n);
  Eigen::MatrixXd G(6, n), QG(6, n);
  for (int i = 0; i < steps_; ++i) {
    const int cols = 3 * (i + 1);
    for (int q = 0; q < 3; ++q) {
      const double s = 0.5 * Ts * (1.0 + kGaussNodes[q]);
      const double w = 0.5 * Ts * kGaussWeights[q];
      const Mat6 flow = Mat6::Identity() + A_ * s;
      const Mat6 P = flow * Phi;
      auto Gc = G.leftCols(cols);
      Gc.noalias() = flow * Gamma.leftCols(cols);
      Gc.middleCols<3>(3 * i) += (s * Mat6::Identity() + 0.5 * s * s * A_) * B;
      auto QGc = QG.leftCols(cols);
      QGc.noalias() = w * Q * Gc;
      H_.topLeftCorner(cols, cols).noalias() += Gc.transpose() * QGc;
      F_.topRows(cols).noalias() += QGc.transpose() * P;
      C0_.noalias() += w * P.transpose() * Q * P;
      periodLinear_[i].topRows(cols).noalias() += QGc.transpose() * flow;
      const int node = 3 * i + q;
      nodeMap_.block(3 * node, 0, 3, cols) = Gc.topRows<3>();
      nodeFree_.middleRows<3>(3 * node) = P.topRows<3>();
      nodeTimes_.push_back(i * Ts + s);
      nodeWeights_.push_back(w);
    }
    Phi = Ad_ * Phi;
    Gamma.leftCols(cols) = (Ad_ * Gamma.leftCols(cols)).eval();
    Gamma.middleCols<3>(3 * i) += Bd_;
    endMap_.block(3 * i, 0, 3, cols) = Gamma.topLeftCorner(3, cols);
    endFree_.middleRows<3>(3 * i) = Phi.topRows<3>();
    contractionFree_[i + 1] = Phi;
    contractionMap_[i + 1] = Gamma;
  }
  Hq_ = H_;
  for (int i = 0; i < steps_; ++i) H_.diagonal().segment<3>(3 * i) += Ts * params.S;
  llt_.compute(H_);
  K_ = -llt_.solve(F_);
  Lt_ = llt_.matrixU();
  T_ = llt_.matrixU().solve(Eigen::MatrixXd::Identity(n, n));
  // T is upper triangular: its products need only its upper half.
  const auto Tu = T_.triangularView<Eigen::Upper>();  // a view of T
  whiteLinear_ = T_.transpose().triangularView<Eigen::Lower>() * F_;
  endMapWhite_ = endMap_ * Tu;
  contractionMapWhite_.resize(contractionMap_.size());
  for (size_t r = 0; r < contractionMap_.size(); ++r) contractionMapWhite_[r] = contractionMap_[r] * Tu;
}

void PositionMpcModel::prepareQuadratureNodes() {
  if (nodeMapWhite_.rows() == nodeMap_.rows()) return;
  nodeMapWhite_ = nodeMap_ * T_.triangularView<Eigen::Upper>();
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
  const int n = size();
  Eigen::Map<Eigen::VectorXd> g(gradient, gradient ? n : 0);
  // g doubles as scratch for H U + F X0 when the caller wants the gradient.
  if (gradient) {
    g.noalias() = H_ * U;
    g.noalias() += F_ * X0;
    const double value = U.dot(g) + U.dot(F_ * X0) + X0.dot(C0_ * X0);
    g *= 2.0;
    return value;
  }
  return U.dot(H_ * U) + 2.0 * U.dot(F_ * X0) + X0.dot(C0_ * X0);
}

// ---------------------------------------------------------------------------------------------

}  // namespace mpc
