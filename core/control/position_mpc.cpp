#include "core/control/position_mpc.hpp"
#include "core/control/nlopt_support.hpp"
#include "core/control/position_mpc_problem.hpp"
#include "core/control/position_mpc_sample.hpp"
#include "core/control/position_sqp.hpp"
#include "core/control/receding_horizon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace mpc {

using namespace position_detail;

namespace {

// A contraction bound below this (1 mm / 1 mm/s scale in L1) is treated as this: it is the
// resolution of the solver tolerances, not a physical requirement.
constexpr double kL1Floor = 1e-6;
// Obstacle check points whose gap exceeds this band (m) in the warm start and in the relaxation's
// plan are left out of the problem; the solution is verified against all of them afterwards and
// the problem grown by any it violates. At the solutions of the paper's run one to a few check
// points of an obstacle are active out of the 30 within 0.6 m, so a narrow band keeps the span of
// the constraint gradients, and with it SLSQP's dense subproblem, small (from up to 90 variables
// to 10-45); a missed one costs a second, warm-started round.
constexpr double kConstraintBand = 0.01;
// The controller's copy of each obstacle is moved this far away from the preferred side of
// evasion and inflated by as much, so it still contains the true obstacle. It breaks the tie of a
// reference through the obstacle's centre, where the constraint's gradient vanishes.
constexpr double kTieBreakShift = 1e-3;
// Budgets of one sample's NLopt runs together (the first try, the problem grown by missed check
// points, the run without contraction): evaluations, which keep runs deterministic, and a
// wall-clock safety net far above what they take, for machines much slower than this one.
constexpr int kMaxEvaluations = 300;
constexpr double kMaxSolveSeconds = 1.0;
// One SLSQP run stops here. It converges on these problems within about 60 evaluations when it
// converges at all; past that it creeps along an obstacle's surface by less than 1e-4 in u per
// step (its quasi-Newton model of the constraints' curvature has gone bad), and the best feasible
// point it has found is kept. So the sample's budget always leaves room for the verification
// rounds and for the run without the contraction.
constexpr int kMaxEvaluationsPerRun = 100;
// Verification rounds of one solve: each adds the check points and bounds the last one violated.
constexpr int kMaxRounds = 8;
// Deeper than this inside the inflated obstacle, a sample is reported infeasible (best effort).
constexpr double kInsideTolerance = 0.005;
// Bounds within this distance of being active in a candidate plan enter the problem.
constexpr double kBoundBand = 1.0;
// Filtered: the elastic SQP's stopping step. Its programmes there creep at a ratio of about 0.8
// once the active set has settled (the augmentation that makes the Hessian positive definite
// stiffens the elastic rows), 20 programmes short of 1e-6, and SLSQP took over at full rank
// (40 ms); the miss no longer moves by then (docs/continuous-path.md, "Eighth pass").
constexpr double kFilteredElasticStep = 1e-3;
// While the vehicle is inside an inflated obstacle, the first control moves at most this far from
// the one applied at the last sample (per axis). Inside, the problem's solution is not continuous
// in the estimate (there is more than one way out, and a fix moves the estimate by centimetres to
// decimetres), and a bound-to-bound swing of u turns the desired attitude by up to 0.5 rad in one
// sample, which the feed-forward I dOmega_d/dt turns into a torque kick the attitude loop then
// takes a second to recover from. 2.5, not the 1.5 the attitude MPC's torque bounds turn in one
// sample from rest: held for the whole way out, 1.5 kept vehicles from turning away in time (GNSS,
// 600 runs: 14 collisions at 1.5, 9 at 2.5; at 3 max error p99 2.2-2.4 m; docs/estimation.md).
constexpr double kRecoverySlew = 2.5;

}  // namespace

PositionMpc::PositionMpc(const VehicleParams& vehicle, const PositionMpcParams& params, double sampleTime,
                         double attitudeLagTime, double attitudeLagShare)
    : vehicle_(vehicle),
      params_(params),
      sampleTime_(sampleTime),
      model_(vehicle.mass, params, sampleTime, filteredLagTime(params, attitudeLagTime), attitudeLagShare),
      problem_(std::make_unique<Problem>()),
      sqp_(std::make_unique<PositionSqp>()) {
  attitudeLagTime_ = attitudeLagTime;
  attitudeLagShare_ = attitudeLagShare;
  reset();
}

PositionMpc::~PositionMpc() = default;

int PositionMpc::lastConstraintCount() const { return problem_->constraintCount(); }

double PositionMpc::lastObjective(const Eigen::VectorXd& w, Eigen::VectorXd* gradient) {
  if (gradient) gradient->resize(w.size());
  return problem_->objective(w.data(), gradient ? gradient->data() : nullptr);
}

Eigen::VectorXd PositionMpc::lastConstraints(const Eigen::VectorXd& w, Eigen::MatrixXd* jacobian) {
  const int m = problem_->constraintCount();
  Eigen::VectorXd values(m);
  // NLopt's Jacobian is row-major (m x n); Eigen's default is column-major, hence n x m here.
  Eigen::MatrixXd gradients(w.size(), m);
  problem_->constraints(static_cast<unsigned>(m), values.data(), w.data(), jacobian ? gradients.data() : nullptr);
  if (jacobian) *jacobian = gradients.transpose();
  return values;
}

void PositionMpc::setParams(const PositionMpcParams& params) {
  params_ = params;
  model_ = PositionMpcModel(vehicle_.mass, params_, sampleTime_, modelLagTime(), attitudeLagShare_);
  lagMaps_.valid = false;
  residualMaps_.valid = false;
  disturbanceMaps_.valid = false;
  if (plan_.size() != model_.size()) reset();
}

void PositionMpc::setTieBreakShift(double metres) {
  tieBreakShift_ = std::isfinite(metres) ? std::max(kTieBreakShift, metres) : kTieBreakShift;
}

void PositionMpc::reset() {
  plan_ = Eigen::VectorXd::Zero(model_.size());
  havePlan_ = false;
  periodStep_ = 0;
  released_ = ContractionRelease::Held;
  predicted_.assign(model_.steps(), Vec3::Zero());
  escapes_.clear();
  lastU_.setZero();
  lastFeedForward_.setZero();
  filterState_.setZero();
  pastSteps_.assign(periodOvershoot_.size(), Vec3::Zero());
  lastSent_.setZero();
}

namespace {

Eigen::VectorXd clampToBounds(const PositionMpc::Problem& pb, const Eigen::VectorXd& plan) {
  return plan.cwiseMax(pb.lower).cwiseMin(pb.upper);
}
// `plan` within its bounds and, period by period, within the slew of its previous (clamped) command
// where the two intervals meet: a point that meets every bound and slew row.
Eigen::VectorXd withinSlewAndBounds(const PositionMpc::Problem& pb, const Eigen::VectorXd& plan) {
  Eigen::VectorXd x = clampToBounds(pb, plan);
  for (int i = 3; i < x.size(); ++i) {
    const double s = pb.slew(i % 3);
    const double low = std::max(pb.lower(i), x(i - 3) - s), high = std::min(pb.upper(i), x(i - 3) + s);
    if (std::isfinite(s) && low <= high) x(i) = std::min(std::max(x(i), low), high);
  }
  return x;
}
bool contractionHolds(const PositionMpc::Problem& pb, const Eigen::VectorXd& plan) {
  return pb.contractionExcess(plan) <= kConstraintTolerance;
}
bool obstaclesHold(PositionMpc::Problem& pb, bool constrained, const Eigen::VectorXd& plan) {
  return !constrained || pb.maxObstacleViolation(plan, nullptr) == 0.0;
}
// Whether an end point of `plan` is inside a quadric obstacle (its radius in the P-metric).
bool planEntersAnObstacle(PositionMpc::Problem& pb, const Eigen::VectorXd& plan) {
  pb.endPositionsFromPlan(plan);
  for (int o = 0; o < static_cast<int>(pb.obstacles.size()); ++o)
    for (int i = 0; i < pb.model->steps(); ++i)
      if (!pb.obstacles[static_cast<size_t>(o)].plane && pb.gap(o, i) < 0.0) return true;
  return false;
}

}  // namespace

void PositionMpc::release(ContractionRelease reason) {
  if (released_ == ContractionRelease::Held) released_ = reason;
  problem_->contractionActive = false;
}

PositionMpcResult PositionMpc::solve(const Vec6& X, double t, const PolylineReference& reference,
                                     const std::vector<Obstacle>& obstacles, AvoidanceMode mode, const Vec3& lag,
                                     const Vec3& disturbance) {
  Sample s;
  s.n = model_.size();
  s.Pp = model_.steps();
  prepareProblem(X, mode);
  s.haveDisturbance = disturbance.allFinite() && !disturbance.isZero(0.0);
  if (s.haveDisturbance) s.disturbance = disturbance;
  exogenousOffsets(s, t, reference, lag);
  contractionBookkeeping(s, X);
  controllerObstacles(s, X, t, reference, obstacles, mode);
  Problem& pb = *problem_;
  s.warm = clampToBounds(pb, shiftedPlan(plan_, havePlan_));  // the previous plan shifted by one sample
  pb.prepareChordAllowances(s.warm);
  s.solved = exactShortcuts(s);
  if (!s.solved) {
    chooseActiveSet(s);
    slsqpRounds(s);
    classify(s);
    s.result.fastPath = s.nloptRuns == 0 && (s.result.status == SolveStatus::Converged || s.result.status == SolveStatus::Infeasible);
  }
  PositionMpcResult& result = s.result;
  const Eigen::VectorXd& U = s.U;
  // Inside an obstacle the plan only keeps the vehicle from going deeper: best effort, reported.
  if (s.insideObstacle && result.status != SolveStatus::Fallback) result.status = SolveStatus::Infeasible;
  result.contractionOk = released_ == ContractionRelease::Held && contractionHolds(pb, U);
  result.release = result.contractionOk ? ContractionRelease::Held
                   : released_ != ContractionRelease::Held ? released_ : ContractionRelease::Solver;
  result.evaluations = pb.evaluations;
  result.u = U.head<3>();

  plan_ = U;
  havePlan_ = true;
  pb.endPositionsFromPlan(U);
  predicted_.resize(s.Pp);
  for (int i = 0; i < s.Pp; ++i) predicted_[i] = pb.endPositions.segment<3>(3 * i);

  const Vec3 realised = model_.lagTime().isZero(0.0) ? result.u : Vec3(model_.realisedInputs(U).head<3>());
  nominalError_ = model_.Ad() * nominalError_ + model_.Bd() * realised + s.firstOffset;
  lastU_ = result.u;
  if (!model_.lagTime().isZero(0.0)) advanceFilter(t, reference, result.u);
  periodStep_ = (periodStep_ + 1) % s.Pp;
  return result;
}

void PositionMpc::prepareProblem(const Vec6& X, AvoidanceMode mode) {
  const int n = model_.size();
  const int Pp = model_.steps();
  Problem& pb = *problem_;
  if (mode == AvoidanceMode::Penalty) model_.prepareQuadratureNodes();
  pb.model = &model_;
  pb.mode = mode;
  pb.epsilon = params_.epsilon;
  pb.X0 = X;
  pb.evaluations = 0;
  pb.solverCalls = 0;
  pb.finiteDifferences = options_.finiteDifferenceGradients;
  // Scratch sized here, so that the solver's callbacks never allocate.
  pb.endPositions.resize(3 * Pp);
  pb.nodePositions.resize(9 * Pp);
  pb.wFull.resize(n);
  pb.gFull.resize(n);
  pb.fdPoint.reserve(n);
}

void PositionMpc::contractionBookkeeping(Sample& s, const Vec6& X) {
  Problem& pb = *problem_;
  // Eq. (12): at a period start the nominal state is the measurement; afterwards it is propagated
  // with the controls actually applied (and the lag model's lag), or, on request, it is the
  // measurement at every sample.
  if (params_.contractionState == ContractionState::Measured) nominalError_ = X;
  if (periodStep_ == 0) {
    periodStartError_ = X;
    nominalError_ = X;
    released_ = ContractionRelease::Held;
  }
  s.result.L1 = 0.5 * X.squaredNorm();
  s.result.L1Bound = std::max(params_.alpha * 0.5 * periodStartError_.squaredNorm(), kL1Floor);
  pb.nominal = nominalError_;
  pb.remaining = s.Pp - periodStep_;
  pb.bound = s.result.L1Bound;
  pb.contractionActive = released_ == ContractionRelease::Held;
  // Filtered: at a period's last sample the end state is one period ahead, and the command reaches
  // it only by the loop's mean share over its first period (a quarter): the contraction asked of
  // the (noisy) state there is met by the period's largest kick, which the loop realises late
  // (docs/continuous-path.md, "Sixth pass"). Out of the control's reach: released as such.
  if (pb.contractionActive && pb.remaining == 1 && !model_.lagTime().isZero(0.0)) release(ContractionRelease::NoControl);
  pb.contractionOffset = s.offsets[pb.remaining];
  if (s.haveLag) pb.contractionOffset.noalias() += lagMaps().contraction[pb.remaining] * s.lag;
  if (s.filtered.feedForwardLag.size() > 0) pb.contractionOffset += filteredContraction(s.filtered, pb.remaining);
  if (s.haveDisturbance) pb.contractionOffset.noalias() += disturbanceMaps().contraction[pb.remaining] * s.disturbance;
}

void PositionMpc::controllerObstacles(Sample& s, const Vec6& X, double t, const PolylineReference& reference,
                                      const std::vector<Obstacle>& obstacles, AvoidanceMode mode) {
  const int Pp = s.Pp;
  Problem& pb = *problem_;
  // Reference at the end points and at the quadrature nodes of the horizon.
  pb.referenceEnd.resize(3 * Pp);
  for (int i = 0; i < Pp; ++i) pb.referenceEnd.segment<3>(3 * i) = reference.at(t + (i + 1) * sampleTime_).position;
  pb.obstacles.clear();
  pb.stepTime = sampleTime_;
  const ReferenceSample now = reference.at(t);
  const Vec3 vehiclePosition = X.head<3>() + now.position;
  const bool uncertain = tieBreakShift_ > kTieBreakShift;
  if (mode != AvoidanceMode::None) {
    for (const Obstacle& o : obstacles) {
      if (!o.quadric()) continue;  // worldObstacles() below
      ControllerObstacle c;
      // Preferred side of evasion: over a sphere (-e3 is up), to the left of the reference
      // around a cylinder. The copy moves away from that side, so a symmetric start leans to it.
      // At rest (the smooth profile's start) the reference's heading is that of its next motion.
      Vec3 preferred = -Vec3::UnitZ();
      if (o.shape == ObstacleShape::Cylinder) {
        Eigen::Vector2d h = now.velocity.head<2>();
        if (h.norm() <= 1e-9) h = reference.at(t + sampleTime_).velocity.head<2>();
        preferred = h.norm() > 1e-9 ? Vec3(-h.y(), h.x(), 0.0).normalized() : Vec3::UnitX();
      }
      if (havePlan_ && uncertain) preferred = sideOfPlan(o, predicted_, now.velocity, sampleTime_, preferred);
      c.center = o.center - tieBreakShift_ * preferred;
      c.velocity = params_.obstacleMotion == ObstacleMotion::Predicted ? o.velocity : Vec3::Zero();
      double radius = o.radius + (mode == AvoidanceMode::Constraints ? params_.safetyMargin : 0.0) + tieBreakShift_;
      // A vehicle already inside the (inflated) obstacle, or heading into it faster than the
      // inputs can stop, cannot meet the constraint at the first check points: relaxToReachable
      // below lowers them to what a recovery plan reaches (docs/estimation.md, "Recovery").
      const Vec3 d = vehiclePosition - c.center;
      const double current = std::sqrt(d.dot(o.constraintP.cwiseProduct(d)));
      if (mode == AvoidanceMode::Constraints && current < radius - kInsideTolerance) s.insideObstacle = true;
      // With an exact state (no chance margin) the rule of no closer than now: the vehicle cannot
      // be deeper than it knows. With an estimate, the recovery below (docs/estimation.md).
      if (mode == AvoidanceMode::Constraints && current < radius) {
        c.within = true;
        if (uncertain) s.recovering = true;
        else radius = current;
      }
      c.squaredRadius = radius * radius;
      c.chordWeight = params_.betweenNodes == BetweenNodes::Chord ? o.constraintP.maxCoeff() : 0.0;
      c.P = o.constraintP;
      c.Q = o.penaltyQ;
      c.K = o.penaltyK;
      pb.obstacles.push_back(c);
    }
  }
  WorldContext world;
  world.vehicle = vehiclePosition;
  world.planPoints.resize(Pp);
  world.referencePoints.resize(Pp);
  for (int i = 0; i < Pp; ++i) world.referencePoints[i] = pb.referenceEnd.segment<3>(3 * i);
  for (int i = 0; i < Pp; ++i)
    world.planPoints[i] = havePlan_ ? predicted_[std::min(i + 1, Pp - 1)] : Vec3(pb.referenceEnd.segment<3>(3 * i));
  world.t = t;
  world.horizon = Pp * sampleTime_;
  for (int i = 0; i < Pp; ++i)
    world.reach = std::max({world.reach, (world.planPoints[i] - vehiclePosition).norm(),
                            (world.referencePoints[i] - vehiclePosition).norm()});
  world.insideTolerance = kInsideTolerance;
  world.reference = &reference;
  world.inside = &s.insideObstacle;
  worldObstacles(obstacles, mode, world);
  s.penalty = mode == AvoidanceMode::Penalty && (!pb.obstacles.empty() || !pb.shapes.empty());
  s.constrained = mode == AvoidanceMode::Constraints && !pb.obstacles.empty();
  pb.chords = s.constrained && params_.betweenNodes == BetweenNodes::Chord;
  pb.start = vehiclePosition;
  pb.referenceStart = now.position;
  pb.chordAllowance.setZero(Pp);  // the release test below checks the obstacles themselves
  // Released at once rather than after a long failed solve (the infeasibility policy). In penalty
  // mode the hard contraction there outweighs any finite penalty and the plan ends its period inside
  // the obstacle; under the filtered lag only, for now (docs/continuous-path.md, "Sixth pass").
  const bool structural = s.constrained || (s.penalty && !model_.lagTime().isZero(0.0));
  if (structural && pb.contractionActive && pb.contractionEndsInsideAnObstacle()) release(ContractionRelease::Obstacle);
  if (s.penalty) {
    const auto& times = model_.nodeTimes();
    pb.referenceNodes.resize(3 * static_cast<int>(times.size()));
    for (size_t q = 0; q < times.size(); ++q) pb.referenceNodes.segment<3>(3 * q) = reference.at(t + times[q]).position;
  }
  pb.lower = stackedBound(params_.uMin, Pp);
  pb.upper = stackedBound(params_.uMax, Pp);
  if (havePlan_ && s.recovering) {
    const Vec3 last = plan_.head<3>(), swing = Vec3::Constant(kRecoverySlew);
    pb.lower.head<3>() = pb.lower.head<3>().cwiseMax(last - swing).cwiseMin(pb.upper.head<3>());
    pb.upper.head<3>() = pb.upper.head<3>().cwiseMin(last + swing).cwiseMax(pb.lower.head<3>());
  }
  limitSlew();
  // On an estimate the violation decays at lambda; exact, within a margin under the slew: what it reaches.
  const bool slew = havePlan_ && pb.slew.array().isFinite().any();
  if (mode == AvoidanceMode::Constraints && (uncertain || slew))
    relaxToReachable(pb, vehiclePosition, params_.uMin, params_.uMax, lagDecayRate_, slew && !uncertain ? &lastU_ : nullptr, !uncertain);
}

bool PositionMpc::exactShortcuts(Sample& s) {
  Problem& pb = *problem_;
  // The unconstrained minimiser of the tracking cost is the exact optimum whenever it is feasible.
  // U = -H^-1 (F X + linear offsets) = -T T' (F X + ...) = -T b, b the whitened linear term.
  s.closedForm = -model_.unwhiten(pb.linearTerm);
  s.U = s.closedForm;
  // The solution of a relaxation is the exact optimum whenever it is feasible: the unconstrained
  // minimiser, or, when it misses the contraction, the minimiser under the contraction alone
  // (whatever the obstacles and bounds did to the unconstrained one).
  s.relaxed = s.closedForm;
  if (!options_.exactShortcuts || s.penalty) return false;
  if (!contractionHolds(pb, s.closedForm)) {
    Eigen::VectorXd w;
    const Vec6 e = model_.contractionFree(pb.remaining) * pb.nominal + pb.contractionOffset;
    if (solveContractionOnly(pb.linearTerm, e, model_.contractionMapWhite(pb.remaining), pb.bound, &w))
      s.relaxed = model_.unwhiten(w);
    else
      release(ContractionRelease::NoControl);  // now, rather than after a failed solve
    if (pb.contractionActive && !pb.slewHolds(s.relaxed) && contractionOutOfSlew()) release(ContractionRelease::NoControl);
  }
  if (s.relaxed == clampToBounds(pb, s.relaxed) && pb.slewHolds(s.relaxed) && contractionHolds(pb, s.relaxed) &&
      obstaclesHold(pb, s.constrained, s.relaxed)) {
    s.U = s.relaxed;
    s.result.status = SolveStatus::ClosedForm;
    return true;
  }
  return false;
}

void PositionMpc::chooseActiveSet(Sample& s) {
  const int n = s.n, Pp = s.Pp;
  Problem& pb = *problem_;
  // Check points and bounds near the warm start or the relaxation's plan enter the problem; the
  // solution is verified against all of them and the problem grown when one is missed.
  pb.checks.clear();
  pb.boundRows.clear();
  // Of a run of check points deep inside an obstacle only the deepest enters: pushing the path
  // out there moves its neighbours out with it, and those still inside are added by the
  // verification. Check points near the surface all enter.
  std::vector<char> chosen(pb.obstacles.size() * Pp, 0);
  std::vector<double> gaps(Pp);
  const Eigen::VectorXd* candidates[] = {&s.warm, &s.relaxed};
  for (const Eigen::VectorXd* candidate : candidates) {
    if (!s.constrained) break;
    pb.endPositionsFromPlan(*candidate);
    for (int o = 0; o < static_cast<int>(pb.obstacles.size()); ++o) {
      for (int i = 0; i < Pp; ++i) gaps[i] = pb.gap(o, i);
      for (int i = 0; i < Pp; ++i) {
        const bool deepest = (i == 0 || gaps[i] <= gaps[i - 1]) && (i + 1 == Pp || gaps[i] <= gaps[i + 1]);
        if (gaps[i] < kConstraintBand && (gaps[i] > -kConstraintBand || deepest)) chosen[o * Pp + i] = 1;
      }
    }
  }
  for (int o = 0; s.constrained && o < static_cast<int>(pb.obstacles.size()); ++o)
    for (int i = 0; i < Pp; ++i)
      if (chosen[o * Pp + i]) pb.checks.push_back({o, i});
  for (const Eigen::VectorXd* candidate : candidates) pb.addNearSlewRows(*candidate, kSlewBand);
  for (int i = 0; i < n; ++i) {
    const double high = std::max(s.warm(i), s.relaxed(i)), low = std::min(s.warm(i), s.relaxed(i));
    if (high > pb.upper(i) - kBoundBand) pb.boundRows.push_back({i, true});
    if (low < pb.lower(i) + kBoundBand) pb.boundRows.push_back({i, false});
  }
}

void PositionMpc::slsqpRounds(Sample& s) {
  const int n = s.n;
  Problem& pb = *problem_;
  const int maxEvaluations = options_.maxEvaluations > 0 ? options_.maxEvaluations : kMaxEvaluations;
  const int runCap = options_.algorithm == NloptAlgorithm::Slsqp ? kMaxEvaluationsPerRun : maxEvaluations;
  const auto solveStart = std::chrono::steady_clock::now();
  const bool reduce = options_.subspaceReduction && !s.penalty;
  const bool filteredLag = !model_.lagTime().isZero(0.0);
  s.lastResort = !pb.slew.array().isFinite().any();
  std::vector<double> tolerances;

  // One NLopt run on `variables` (y over the subspace, else w) for the problem's m constraints.
  auto runNlopt = [&](Eigen::VectorXd& variables, bool useSubspace, int m) {
    ++s.nloptRuns;
    const auto size = static_cast<unsigned>(variables.size());
    nlopt_opt opt = createOptimizer(options_, size);
    nlopt_set_min_objective(opt, useSubspace ? reducedObjectiveThunk : objectiveThunk, &pb);
    // Stopping tests: w is in sqrt(cost) units (Z is orthonormal, so y has the same scale). Looser
    // tests (1e-4) stop SLSQP a few 1e-3 short of the optimum in u, about 10 mN, and the closed
    // loop then depends on where it stopped; these leave well under a millinewton. The penalty
    // terms' steep, nonconvex landscape would take many more iterations for the same.
    nlopt_set_xtol_abs1(opt, s.penalty ? 1e-5 : 1e-6);
    nlopt_set_ftol_rel(opt, s.penalty ? 1e-8 : 1e-10);
    nlopt_set_maxeval(opt, std::max(1, std::min(runCap, maxEvaluations - pb.solverCalls)));
    nlopt_set_maxtime(opt, std::max(kMaxSolveSeconds - secondsSince(solveStart), 1e-4));
    if (m > 0)
      nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(m), useSubspace ? reducedConstraintsThunk : constraintsThunk,
                                       &pb, tolerances.data());
    double f = 0.0;
    s.code = nlopt_optimize(opt, variables.data(), &f);
    nlopt_destroy(opt);
  };

  // One run from plan x (in U), over all of w or over the subspace of the constraints.
  auto runOnce = [&](Eigen::VectorXd& x) {
    Eigen::VectorXd w = model_.whiten(x);
    const int m = pb.constraintCount();
    tolerances.assign(m, kConstraintTolerance);
    pb.jacobianFull.resize(static_cast<size_t>(m) * n);
    pb.fdUp.reserve(m);
    pb.fdDown.reserve(m);
    if (reduce) pb.buildSubspace();
    // At full rank Z is a rotation of w: the same problem, for the SQP at a tenth of SLSQP's cost.
    const bool useSubspace = reduce && pb.Z.cols() > 0 && pb.Z.cols() <= n;
    Eigen::VectorXd variables = useSubspace ? Eigen::VectorXd(pb.Z.transpose() * (w + pb.linearTerm)) : w;
    // The fast path; SLSQP unless it verified a solution or showed none exists (best effort found).
    bool fast = false;
    if (useSubspace && options_.positionSqp && !options_.finiteDifferenceGradients &&
        options_.algorithm == NloptAlgorithm::Slsqp) {
      Eigen::VectorXd y = variables;
      sqp_->setColumnwiseSchur(filteredLag);
      sqp_->setElasticStepTolerance(filteredLag ? kFilteredElasticStep : PositionSqp::kElasticStepTolerance);
      const PositionSqpOutcome outcome = sqp_->solve(pb, y);
      pb.evaluations += outcome.evaluations;
      if (outcome.solved || outcome.infeasible || outcome.betterStart) variables = y;
      fast = outcome.solved || outcome.infeasible;
      s.sqpInfeasible = outcome.infeasible;
      if (fast) s.code = NLOPT_SUCCESS;
    }
    if (!fast) runNlopt(variables, useSubspace, m);
    if (useSubspace) w = pb.Z * variables - pb.linearTerm;
    else w = variables;
    x = model_.unwhiten(w);
  };

  // Solves from plan `x` (in U), growing the problem by whatever the solution violates that was
  // left out, at most kMaxRounds times; with the SQP, from within the bounds (docs/controllers.md).
  auto solveFrom = [&](Eigen::VectorXd& x) {
    for (int round = 0; round < kMaxRounds && pb.solverCalls < maxEvaluations; ++round) {
      s.sqpInfeasible = false;
      runOnce(x);
      if (!x.allFinite()) return;
      // Filtered: a problem shown to have no solution keeps none as it grows; while a remedy is
      // left (the contraction's release, the wider slew), the rounds stop here and it is taken
      // (docs/continuous-path.md, "Eighth pass").
      if (s.sqpInfeasible && filteredLag && (pb.contractionActive || !s.lastResort)) return;
      std::vector<CheckPoint> missedChecks;
      std::vector<BoundRow> missedBounds;
      if (s.constrained) pb.maxObstacleViolation(x, &missedChecks);
      pb.missingBounds(x, &missedBounds);
      if (missedChecks.empty() && missedBounds.empty()) return;
      pb.checks.insert(pb.checks.end(), missedChecks.begin(), missedChecks.end());
      pb.boundRows.insert(pb.boundRows.end(), missedBounds.begin(), missedBounds.end());
      // Filtered: from within the slew as well (the second sample's plan leaves it by tens of rows
      // a round; started there, the SQP has only the contraction and the obstacles to meet).
      if (reduce && options_.positionSqp && !missedBounds.empty())
        x = filteredLag ? withinSlewAndBounds(pb, x) : clampToBounds(pb, x);
    }
  };

  Eigen::VectorXd& U = s.U;
  U = s.warm;
  solveFrom(U);
  // Infeasibility policy (docs/design.md): a contraction that cannot hold with the obstacles and the
  // bounds is released for the rest of this period; obstacles stay hard. Under the slew, where no plan
  // within it keeps the obstacles the slew is doubled for this sample; if that fails too, a release
  // here is taken back and the least violating effort flown (docs/continuous-path.md).
  const ContractionRelease before = released_;
  const bool failed = pb.contractionActive && (!U.allFinite() || !contractionHolds(pb, clampToBounds(pb, U)) ||
                                               !obstaclesHold(pb, s.constrained, clampToBounds(pb, U)));
  // Penalty mode under the filtered lag: a plan that meets the contraction and enters an obstacle was
  // drawn in by it (a finite penalty against a hard constraint); released, as where it can only end
  // inside one (controllerObstacles), and solved again without it.
  const bool drawnIn = !failed && s.penalty && pb.contractionActive && !model_.lagTime().isZero(0.0) &&
                       planEntersAnObstacle(pb, U);
  const bool releasing = failed || drawnIn;
  if (releasing) {
    release(failed ? ContractionRelease::Solver : ContractionRelease::Obstacle);
    if (!U.allFinite()) U = s.warm;
    solveFrom(U);
  }
  s.lastResort = true;  // what obstaclesWithinWiderSlew solves is within the wider slew
  if (s.constrained && !obstaclesWithinWiderSlew(U, s.warm, solveFrom, releasing ? &before : nullptr) && releasing) {
    released_ = before;
    pb.contractionActive = true;
  }
}

void PositionMpc::classify(Sample& s) {
  Problem& pb = *problem_;
  PositionMpcResult& result = s.result;
  if (!s.U.allFinite() || s.code == NLOPT_INVALID_ARGS || s.code == NLOPT_OUT_OF_MEMORY) {
    s.U = s.warm;
    result.status = SolveStatus::Fallback;
    return;
  }
  s.U = clampToBounds(pb, s.U);  // SLSQP may end a rounding error outside a bound row
  result.maxObstacleViolation = s.constrained ? pb.maxObstacleViolation(s.U, nullptr) : 0.0;
  if (result.maxObstacleViolation > 0.0)
    result.status = SolveStatus::Infeasible;
  else
    result.status = s.code == NLOPT_MAXEVAL_REACHED || s.code == NLOPT_MAXTIME_REACHED ? SolveStatus::IterationCap
                                                                                     : SolveStatus::Converged;
}

}  // namespace mpc
