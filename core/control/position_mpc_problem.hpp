#pragma once
// The position MPC's NLopt problem (internal to position_mpc*.cpp): its data, the evaluators of
// its objective and constraints, in the whitened variables w and in the subspace y of the
// constraints, and the callbacks NLopt calls.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>


#include "core/control/position_mpc.hpp"
#include "core/plant/shapes.hpp"

namespace mpc {
namespace position_detail {

// A constraint counts as met within this (m^2 in the P-metric for an obstacle, L1 units for the
// contraction).
constexpr double kConstraintTolerance = 1e-7;
// A constraint gradient with less than this fraction of its norm outside the span of those before
// it adds no direction to the subspace.
constexpr double kDependent = 1e-12;
// Under the chord guarantee each end point's allowance is for a chord this much longer than the
// longer of its chords in the warm start and the reference (or, when a solution's chord outgrew
// it, in that solution): room for the solution to lengthen its chords without another round.
constexpr double kChordSlack = 1.1;
// No allowance exceeds that of a chord this many times the reference's longest in the horizon, plus
// kChordFloor (m, for a reference at rest): the warm start of a failed sample can swing its
// controls bound to bound, and an allowance taken from its chords would make the next problem
// infeasible in turn (a random draw of the settings flew into the cylinder that way).
constexpr double kChordCapFactor = 2.0;
constexpr double kChordFloor = 0.02;
// Slew rows within this fraction of their slew in a candidate plan enter the problem; where no
// plan within the command slew keeps the obstacles, the slew is multiplied by kSlewWidening once.
constexpr double kSlewBand = 0.25;
constexpr double kSlewWidening = 2.0;

struct ControllerObstacle {
  Vec3 center;    // where it is at the sample's time (t)
  Vec3 velocity;  // m/s; zero under obstacle_motion "static"
  double squaredRadius;  // (r + margin + tie-break)^2 in the P-metric
  Vec3 P, Q;
  double K;
  // Weight of the chord allowance in this obstacle's squared radius: P's largest entry (a P-metric
  // chord is at most its square root times the Euclidean one), less while the vehicle is still
  // within the inflated radius (docs/continuous-path.md), 0 without the chord guarantee.
  double chordWeight = 0.0;
  // A supporting-plane check instead (a convex part of a box, prism or cylinder with ends, a fence,
  // the ground, a ceiling; docs/world-shapes.md): at end point i, normals[i] . (p - points[i]
  // moved with the velocity) >= levels[i]. P then marks the axes the normals use.
  bool plane = false;
  std::vector<Vec3> normals, points;
  std::vector<double> levels;
  // Per end point, the squared radius a recovery plan reaches when the vehicle is already within
  // (or heading into) the inflated radius; empty when the full radius is reachable everywhere
  // (relaxToReachable below, docs/estimation.md "Recovery").
  std::vector<double> reachable;
  bool within = false;  // the vehicle is within the inflated radius (a plane's margin) now
};

// A box, prism or cylinder with ends in penalty mode: K / (epsilon + (d + radius)^2) at the nodes,
// d its signed distance (a sphere's form, eq. 22 with Q = I).
struct PenaltyShape {
  Obstacle obstacle;  // where it is at the sample's time
  ConvexPart extrusion;  // its footprint extruded, for the distance (no allocation in the callback)
  Vec3 velocity;
};

struct CheckPoint {
  int obstacle;
  int step;
};

struct BoundRow {
  int index;   // component of U
  bool upper;  // U_index <= upper bound, else >= lower bound
  // A slew row instead: U_index - U_(index - 3) (the same axis one period before) within
  // +-slew(index % 3), what the attitude loop can turn the thrust by in one period.
  bool slew = false;
};

}  // namespace position_detail

using position_detail::BoundRow;
using position_detail::CheckPoint;
using position_detail::ControllerObstacle;
using position_detail::PenaltyShape;
using position_detail::kConstraintTolerance;
using position_detail::kDependent;
using position_detail::kChordSlack;
using position_detail::kChordCapFactor;
using position_detail::kChordFloor;
using position_detail::kSlewBand;
using position_detail::kSlewWidening;

// The NLopt problem in whitened variables w (U = T w). The objective is half the tracking cost
// (Hessian exactly I) plus half the penalty terms.
struct PositionMpc::Problem {
  const PositionMpcModel* model = nullptr;
  AvoidanceMode mode = AvoidanceMode::None;
  double epsilon = 0.01;
  double stepTime = 0.0;  // s between the horizon's end points (end point i is at t + (i + 1) stepTime)
  Vec6 X0 = Vec6::Zero();
  bool contractionActive = false;
  int remaining = 0;
  Vec6 nominal = Vec6::Zero();
  double bound = 0.0;
  std::vector<ControllerObstacle> obstacles;
  std::vector<PenaltyShape> shapes;
  std::vector<CheckPoint> checks;   // obstacle check points in the problem
  std::vector<BoundRow> boundRows;  // input bounds in the problem (the others are verified after)
  Eigen::VectorXd referenceEnd, referenceNodes;  // inertial reference at end points and nodes
  Eigen::VectorXd lower, upper;
  // Largest change of each axis' command from one period to the next (infinite: none).
  Vec3 slew = Vec3::Constant(std::numeric_limits<double>::infinity());
  const Eigen::MatrixXd& rowMap(const BoundRow& b) const { return b.slew ? model->commandChangesWhite() : model->whitening(); }
  double rowLimit(const BoundRow& b) const {
    if (b.slew) return b.upper ? slew(b.index % 3) : -slew(b.index % 3);
    return b.upper ? upper(b.index) : lower(b.index);
  }
  Eigen::VectorXd linearTerm;                    // b = T^T (F X0 + sum_i L_i D_i)
  Eigen::VectorXd endOffsets, nodeOffsets;       // position part of the exogenous offsets
  Vec6 contractionOffset = Vec6::Zero();
  Eigen::VectorXd endPositions, nodePositions, U;  // scratch
  // The chord guarantee (between_nodes "chord"): each end point keeps sqrt(r^2 + (l/2)^2) from an
  // obstacle, l its longer adjacent chord, so that the chords keep r. The solver's constraints use
  // the allowance (l/2)^2 fixed per end point; a plan is verified with its own chords.
  bool chords = false;
  Vec3 start = Vec3::Zero();        // the vehicle's position now: the first chord's start
  Vec3 referenceStart = Vec3::Zero();  // the reference's now: its own first chord's start
  Eigen::VectorXd chordAllowance;   // per end point, (l/2)^2 in m^2
  Eigen::VectorXd planAllowance;    // the same for the plan last verified (scratch)
  double chordCap = 0.0;            // the largest allowance, m^2
  int evaluations = 0;   // of the objective, finite-difference probes included
  int solverCalls = 0;   // NLopt's evaluations, which the sample's budget counts
  bool finiteDifferences = false;
  std::vector<double> fdPoint, fdUp, fdDown;  // scratch of the finite-difference gradients
  // Subspace reduction: w = -b + Z y (Z orthonormal, n x k), with scratch for the mapping.
  Eigen::MatrixXd Z;
  Eigen::VectorXd wFull, gFull, coefficients;
  Eigen::MatrixXd axisBasis[3];                  // each axis's basis vectors, on its entries alone
  std::vector<Eigen::Index> axisColumns[3];      // their columns in Z
  Eigen::VectorXd wAxis;
  std::vector<double> jacobianFull;
  Eigen::MatrixXd reducedMap;
  Eigen::VectorXd reducedOffset, reducedValues;
  double reducedConstant = 0.0;

  // The obstacle's centre at end point `step` and at time t + tau: constant-velocity motion,
  // fixed-size arithmetic (called inside the solver's callbacks).
  Vec3 centreAtStep(const ControllerObstacle& o, int step) const { return centreAt(o, (step + 1) * stepTime); }
  static Vec3 centreAt(const ControllerObstacle& o, double tau) { return o.center + tau * o.velocity; }
  // What a check point's position is measured from: the centre, or the plane's point.
  Vec3 anchorAtStep(const ControllerObstacle& o, int step) const {
    return o.plane ? Vec3(o.points[static_cast<size_t>(step)] + (step + 1) * stepTime * o.velocity) : centreAtStep(o, step);
  }
  // The constraint value (<= 0 when met) of a check point at offset d from its anchor, a quadric's
  // radius grown by its chord allowance. A plane needs none: a chord whose ends are on the safe
  // side of one half-space stays there (convexity).
  static double checkOf(const ControllerObstacle& o, int step, const Vec3& d, const Eigen::VectorXd& allowance) {
    if (o.plane) return o.levels[static_cast<size_t>(step)] - o.normals[static_cast<size_t>(step)].dot(d);
    return squaredRadiusAt(o, step, allowance) - d.dot(o.P.cwiseProduct(d));
  }
  // Its gradient with respect to d.
  static Vec3 checkGradient(const ControllerObstacle& o, int step, const Vec3& d) {
    return o.plane ? Vec3(-o.normals[static_cast<size_t>(step)]) : Vec3(-2.0 * o.P.cwiseProduct(d));
  }

  // The squared radius end point `step` keeps from `o` with the allowances `allowance`.
  static double squaredRadiusAt(const ControllerObstacle& o, int step, const Eigen::VectorXd& allowance) {
    const double wanted = o.squaredRadius + o.chordWeight * allowance(step);
    return o.reachable.empty() ? wanted : std::min(wanted, o.reachable[static_cast<size_t>(step)]);
  }

  // Per end point of endPositions, (l/2)^2 of the longer of its two chords: from the end point
  // before it (`from` for the first) and to the one after it.
  void halfChordsSquared(Eigen::VectorXd& allowance, Vec3 from) const {
    for (int i = 0; i < model->steps(); ++i) {
      const Vec3 to = endPositions.segment<3>(3 * i);
      const double chord = 0.25 * (to - from).squaredNorm();
      allowance(i) = chord;
      if (i > 0) allowance(i - 1) = std::max(allowance(i - 1), chord);
      from = to;
    }
  }

  // The allowances for this sample, from the reference's chords and the warm start's, and each
  // obstacle's chord weight: P's largest entry, lowered while the vehicle is inside the inflated
  // radius, so that the first end point asks no more than the distance it has now (the rule for a
  // vehicle inside the obstacle itself, applied to the inflation).
  void prepareChordAllowances(const Eigen::VectorXd& warm) {
    const int steps = model->steps();
    chordAllowance.setZero(steps);
    planAllowance.setZero(steps);
    if (!chords) return;
    endPositions = referenceEnd;
    halfChordsSquared(planAllowance, referenceStart);
    const double longest = 2.0 * std::sqrt(planAllowance.maxCoeff());
    chordCap = std::pow(0.5 * (kChordCapFactor * longest + kChordFloor), 2);
    endPositionsFromPlan(warm);
    halfChordsSquared(chordAllowance, start);
    chordAllowance = ((kChordSlack * kChordSlack) * chordAllowance.cwiseMax(planAllowance)).cwiseMin(chordCap);
    for (ControllerObstacle& o : obstacles) {
      if (o.plane) continue;  // no allowance (checkOf)
      const Vec3 d = start - o.center;
      const double current = d.dot(o.P.cwiseProduct(d)), wanted = o.squaredRadius + o.chordWeight * chordAllowance(0);
      if (current < wanted && chordAllowance(0) > 0.0)
        o.chordWeight = std::max(0.0, (current - o.squaredRadius) / chordAllowance(0));
    }
  }

  Eigen::Index reducedRows() const {
    return (contractionActive ? 6 : 0) + 3 * static_cast<Eigen::Index>(checks.size()) +
           static_cast<Eigen::Index>(boundRows.size());
  }

  // Orthonormal basis of the gradients' span of every constraint now in the problem: Gram-Schmidt
  // with one reorthogonalisation (as stable as Householder here, and without forming Q), a
  // generator dropped when less than kDependent of it is left outside the span so far. The
  // generators are the rows of the reduced problem's maps, so their coefficients in the basis are
  // those maps' rows in y (later basis vectors are orthogonal to them): the maps come for free.
  void buildSubspace() {
    const int n = model->size();
    Eigen::Index generators = static_cast<Eigen::Index>(boundRows.size()) + (contractionActive ? 6 : 0);
    for (const CheckPoint& c : checks) generators += (obstacles[c.obstacle].P.array() != 0.0).count();
    const Eigen::Index capacity = std::min<Eigen::Index>(generators, n);
    reducedMap.setZero(reducedRows(), capacity);
    Eigen::Index rank = 0, row = 0;
    bool mapsComplete = true;
    // Every generator is a row of a whitened map, and those are block-diagonal in the axes (the
    // model's axes do not interact): a generator lies on the entries of one axis (axis, axis + 3,
    // ...), and so does every basis vector made from it. Basis vectors of the other axes are
    // exactly orthogonal to it, so each axis's Gram-Schmidt runs on its own entries alone, a third
    // of the work, and Z is assembled from the axes' bases at the end.
    const int perAxis = n / 3;
    wAxis.resize(perAxis);
    for (int axis = 0; axis < 3; ++axis) {
      axisBasis[axis].resize(perAxis, perAxis);
      axisColumns[axis].clear();
    }
    auto add = [&](const Eigen::MatrixXd& map, Eigen::Index mapRow, int axis) {
      const Eigen::Index r = row++;
      if (rank == capacity) {
        mapsComplete = false;
        return;
      }
      for (int c = 0; c < perAxis; ++c) wAxis(c) = map(mapRow, 3 * c + axis);
      const double original = wAxis.norm();
      if (!(original > 0.0)) return;
      const Eigen::MatrixXd& basis = axisBasis[axis];
      const std::vector<Eigen::Index>& columns = axisColumns[axis];
      const Eigen::Index k = static_cast<Eigen::Index>(columns.size());
      for (int pass = 0; pass < 2 && k > 0; ++pass) {
        coefficients.head(k).noalias() = basis.leftCols(k).transpose() * wAxis;
        wAxis.noalias() -= basis.leftCols(k) * coefficients.head(k);
        for (Eigen::Index j = 0; j < k; ++j) reducedMap(r, columns[static_cast<size_t>(j)]) += coefficients(j);
      }
      const double left = wAxis.norm();
      if (left <= kDependent * original || k == perAxis) return;
      reducedMap(r, rank) = left;
      axisBasis[axis].col(k) = wAxis / left;
      axisColumns[axis].push_back(rank++);
    };
    coefficients.resize(perAxis);
    if (contractionActive) {
      const Eigen::MatrixXd& C = model->contractionMapWhite(remaining);
      for (int r = 0; r < 6; ++r) add(C, r, r % 3);  // rows x, y, z, vx, vy, vz
    }
    for (const CheckPoint& c : checks)
      for (int axis = 0; axis < 3; ++axis) {
        if (obstacles[c.obstacle].P(axis) != 0.0) add(model->endPositionMapWhite(), 3 * c.step + axis, axis);
        else ++row;  // filled below
      }
    for (const BoundRow& b : boundRows) add(rowMap(b), b.index, b.index % 3);
    Z.setZero(n, rank);
    for (int axis = 0; axis < 3; ++axis)
      for (size_t j = 0; j < axisColumns[axis].size(); ++j)
        for (int c = 0; c < perAxis; ++c) Z(3 * c + axis, axisColumns[axis][j]) = axisBasis[axis](c, static_cast<Eigen::Index>(j));
    if (rank == 0) return;  // no constraint: the caller runs over all of w
    reducedMap.conservativeResize(Eigen::NoChange, rank);
    buildReducedMaps(mapsComplete);
  }

  // Every constraint of the reduced problem is a function of an affine image of y: the contraction
  // of the period's end state (6 rows), a check point of its position minus the obstacle's centre
  // (3 rows), a bound row of one control (1 row). Composed with Z once per problem (by
  // buildSubspace, unless `mapsKnown` is false), so that an evaluation costs O(rows k) instead of
  // the O(n^2) of the maps in w. And since Z'Z = I, the objective 1/2 |w|^2 + b'w is
  // 1/2 |y|^2 - 1/2 |b|^2 (+ the constant of the cost).
  void buildReducedMaps(bool mapsKnown) {
    const Eigen::Index rows = reducedRows();
    if (!mapsKnown) reducedMap.resize(rows, Z.cols());
    reducedOffset.resize(rows);
    reducedValues.resize(rows);
    Eigen::Index r = 0;
    auto append = [&](const auto& map, const auto& offset) {
      const Eigen::Index count = map.rows();
      if (!mapsKnown) reducedMap.middleRows(r, count).noalias() = map * Z;
      reducedOffset.segment(r, count) = offset;
      reducedOffset.segment(r, count).noalias() -= map * linearTerm;
      r += count;
    };
    if (contractionActive)
      append(model->contractionMapWhite(remaining),
             Vec6(contractionOffset + model->contractionFree(remaining) * nominal));
    for (const CheckPoint& c : checks) {
      const Vec3 free = model->endPositionFree().middleRows<3>(3 * c.step) * X0 +
                        referenceEnd.segment<3>(3 * c.step) + endOffsets.segment<3>(3 * c.step) -
                        anchorAtStep(obstacles[c.obstacle], c.step);
      // An axis the obstacle's metric ignores (a cylinder's vertical) was no generator.
      for (int axis = 0; axis < 3 && mapsKnown; ++axis)
        if (obstacles[c.obstacle].P(axis) == 0.0)
          reducedMap.row(r + axis).noalias() = model->endPositionMapWhite().row(3 * c.step + axis) * Z;
      append(model->endPositionMapWhite().middleRows<3>(3 * c.step), free);
    }
    for (const BoundRow& b : boundRows) append(rowMap(b).row(b.index), Eigen::Matrix<double, 1, 1>::Zero());
    reducedConstant = -0.5 * linearTerm.squaredNorm() + 0.5 * X0.dot(model->constantCost() * X0);
  }

  double reducedObjective(const double* y, double* grad) {
    ++evaluations;
    const Eigen::Map<const Eigen::VectorXd> yv(y, Z.cols());
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, Z.cols()) = yv;
    return 0.5 * yv.squaredNorm() + reducedConstant;
  }

  void reducedConstraints(unsigned m, double* result, const double* y, double* grad) {
    const Eigen::Index k = Z.cols();
    reducedValues.noalias() = reducedMap * Eigen::Map<const Eigen::VectorXd>(y, k);
    reducedValues += reducedOffset;
    auto gradRow = [&](unsigned row) { return Eigen::Map<Eigen::VectorXd>(grad + static_cast<size_t>(row) * k, k); };
    unsigned c = 0;
    Eigen::Index r = 0;
    if (contractionActive && c < m) {
      const Vec6 end = reducedValues.segment<6>(r);
      result[c] = 0.5 * end.squaredNorm() - bound;
      if (grad) gradRow(c).noalias() = reducedMap.middleRows<6>(r).transpose() * end;
      ++c;
      r += 6;
    }
    for (const CheckPoint& check : checks) {
      if (c >= m) break;
      const ControllerObstacle& o = obstacles[check.obstacle];
      const Vec3 d = reducedValues.segment<3>(r);
      result[c] = checkOf(o, check.step, d, chordAllowance);
      if (grad) gradRow(c).noalias() = reducedMap.middleRows<3>(r).transpose() * checkGradient(o, check.step, d);
      ++c;
      r += 3;
    }
    for (const BoundRow& b : boundRows) {
      if (c >= m) break;
      const double Ui = reducedValues(r);
      result[c] = b.upper ? Ui - rowLimit(b) : rowLimit(b) - Ui;
      if (grad) gradRow(c) = (b.upper ? 1.0 : -1.0) * reducedMap.row(r).transpose();
      ++c;
      ++r;
    }
  }

  Eigen::VectorXd realised;  // endPositionsFromPlan's realised input, with an input lag
  void endPositionsFromWhite(const double* w) {
    const Eigen::Map<const Eigen::VectorXd> wv(w, model->size());
    endPositions.noalias() = model->endPositionMapWhite() * wv;
    endPositions.noalias() += model->endPositionFree() * X0;
    endPositions += referenceEnd + endOffsets;
  }
  // By the recursion X_{i+1} = Ad X_i + Bd u_i from X0 (the stacked maps' own construction):
  // O(Pp) fixed-size products instead of the O(Pp^2) of endPositionMap() * plan.
  void endPositionsFromPlan(const Eigen::VectorXd& commands) {
    // With an input lag the recursion runs on the realised input (not in a solver's callback).
    const Eigen::VectorXd& plan = model->lagTime().isZero(0.0) ? commands : (realised = model->realisedInputs(commands));
    Vec6 X = X0;
    for (int i = 0; i < model->steps(); ++i) {
      X = model->Ad() * X + model->Bd() * plan.segment<3>(3 * i);
      endPositions.segment<3>(3 * i) = X.head<3>();
    }
    endPositions += referenceEnd + endOffsets;
  }

  double objective(const double* w, double* grad) {
    ++evaluations;
    const int n = model->size();
    const Eigen::Map<const Eigen::VectorXd> wv(w, n);
    double value = 0.5 * wv.squaredNorm() + wv.dot(linearTerm) + 0.5 * X0.dot(model->constantCost() * X0);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = wv + linearTerm;
    if (mode != AvoidanceMode::Penalty || (obstacles.empty() && shapes.empty())) return value;
    nodePositions.noalias() = model->nodePositionMapWhite() * wv;
    nodePositions.noalias() += model->nodePositionFree() * X0;
    nodePositions += referenceNodes + nodeOffsets;
    const auto& weights = model->nodeWeights();
    const auto& times = model->nodeTimes();
    const int nodes = static_cast<int>(weights.size());
    for (const ControllerObstacle& o : obstacles) {
      for (int q = 0; q < nodes; ++q) {
        const Vec3 d = nodePositions.segment<3>(3 * q) - centreAt(o, times[q]);
        const double denominator = epsilon + d.dot(o.Q.cwiseProduct(d));
        value += 0.5 * weights[q] * o.K / denominator;
        if (grad) {
          const Vec3 dPosition = (-weights[q] * o.K / (denominator * denominator)) * o.Q.cwiseProduct(d);
          Eigen::Map<Eigen::VectorXd>(grad, n).noalias() +=
              model->nodePositionMapWhite().middleRows<3>(3 * q).transpose() * dPosition;
        }
      }
    }
    for (const PenaltyShape& shape : shapes) {
      for (int q = 0; q < nodes; ++q) {
        const Vec3 p = nodePositions.segment<3>(3 * q) - times[q] * shape.velocity;
        Vec3 g;
        const double d = shape.obstacle.shape == ObstacleShape::Box ? shape.obstacle.signedDistance(p, &g)
                                                                     : shape.extrusion.signedDistance(p, &g);
        const double reach = std::max(d + shape.obstacle.radius, 0.0);
        const double denominator = epsilon + reach * reach;
        value += 0.5 * weights[q] * shape.obstacle.penaltyK / denominator;
        if (grad && reach > 0.0) {
          const Vec3 dPosition = (-weights[q] * shape.obstacle.penaltyK * reach / (denominator * denominator)) * g;
          Eigen::Map<Eigen::VectorXd>(grad, n).noalias() +=
              model->nodePositionMapWhite().middleRows<3>(3 * q).transpose() * dPosition;
        }
      }
    }
    return value;
  }

  int constraintCount() const {
    return (contractionActive ? 1 : 0) + static_cast<int>(checks.size() + boundRows.size());
  }

  void constraints(unsigned m, double* result, const double* w, double* grad) {
    const int n = model->size();
    const Eigen::Map<const Eigen::VectorXd> wv(w, n);
    endPositionsFromWhite(w);
    unsigned k = 0;
    auto gradRow = [&](unsigned row) { return Eigen::Map<Eigen::VectorXd>(grad + static_cast<size_t>(row) * n, n); };
    if (contractionActive && k < m) {
      const Eigen::MatrixXd& map = model->contractionMapWhite(remaining);
      // Accumulated in place: a dynamic-size product inside a sum would be evaluated into a
      // heap-allocated temporary, here inside the solver's callback.
      Vec6 end = contractionOffset;
      end.noalias() += model->contractionFree(remaining) * nominal;
      end.noalias() += map * wv;
      result[k] = 0.5 * end.squaredNorm() - bound;
      if (grad) gradRow(k).noalias() = map.transpose() * end;
      ++k;
    }
    for (const CheckPoint& c : checks) {
      if (k >= m) break;
      const ControllerObstacle& o = obstacles[c.obstacle];
      const Vec3 d = endPositions.segment<3>(3 * c.step) - anchorAtStep(o, c.step);
      result[k] = checkOf(o, c.step, d, chordAllowance);
      if (grad)
        gradRow(k).noalias() =
            model->endPositionMapWhite().middleRows<3>(3 * c.step).transpose() * checkGradient(o, c.step, d);
      ++k;
    }
    for (const BoundRow& b : boundRows) {
      if (k >= m) break;
      // T is upper triangular: U_i depends on w_j for j >= i only (a slew row on j >= i - 3).
      const Eigen::MatrixXd& T = rowMap(b);
      const int i = b.slew ? b.index - 3 : b.index;
      const double Ui = T.row(b.index).tail(n - i).dot(wv.tail(n - i));
      result[k] = b.upper ? Ui - rowLimit(b) : rowLimit(b) - Ui;
      if (grad) {
        auto g = gradRow(k);
        g.head(i).setZero();
        g.tail(n - i) = (b.upper ? 1.0 : -1.0) * T.row(b.index).tail(n - i).transpose();
      }
      ++k;
    }
  }

  // True when every plan that meets the contraction ends its period inside one obstacle. The
  // contraction holds the end state's error within sqrt(2 beta) of zero, and the check point at the
  // period's end is that error plus the reference there plus the measured state's offset from the
  // nominal one, propagated: a ball of positions. Inside an obstacle's region as a whole, no control
  // sequence meets both (docs/controllers.md, "Infeasibility policy": the paper's reference at 6 s is inside
  // the sphere).
  bool contractionEndsInsideAnObstacle() const {
    const int step = remaining - 1;
    const Vec3 centre = referenceEnd.segment<3>(3 * step) +
                        (model->contractionFree(remaining) * (X0 - nominal)).head<3>();
    const double reach = std::sqrt(2.0 * bound);
    for (const ControllerObstacle& o : obstacles) {
      const Vec3 d = centre - anchorAtStep(o, step);
      if (o.plane) {
        if (o.normals[static_cast<size_t>(step)].dot(d) + reach < o.levels[static_cast<size_t>(step)]) return true;
        continue;
      }
      if (std::sqrt(d.dot(o.P.cwiseProduct(d))) + std::sqrt(o.P.maxCoeff()) * reach < std::sqrt(o.squaredRadius)) return true;
    }
    return false;
  }

  double contractionExcess(const Eigen::VectorXd& plan) const {
    if (!contractionActive) return 0.0;
    const Vec6 end = model->contractionFree(remaining) * nominal + model->contractionResponse(remaining, plan) + contractionOffset;
    return 0.5 * end.squaredNorm() - bound;
  }

  double checkValue(int o, int step) const {
    const ControllerObstacle& ob = obstacles[o];
    return checkOf(ob, step, Vec3(endPositions.segment<3>(3 * step) - anchorAtStep(ob, step)), planAllowance);
  }

  // Largest obstacle violation of `plan` over every check point, with the plan's own chords;
  // collects those not in the problem (and then lets an allowance its chord outgrew grow).
  double maxObstacleViolation(const Eigen::VectorXd& plan, std::vector<CheckPoint>* missing) {
    endPositionsFromPlan(plan);
    if (chords) {
      halfChordsSquared(planAllowance, start);
      planAllowance = planAllowance.cwiseMin(chordCap);  // what the guarantee covers
      for (int i = 0; missing && i < planAllowance.size(); ++i)
        if (planAllowance(i) > chordAllowance(i))
          chordAllowance(i) = std::min(chordCap, kChordSlack * kChordSlack * planAllowance(i));
    }
    double worst = 0.0;
    for (int o = 0; o < static_cast<int>(obstacles.size()); ++o) {
      for (int i = 0; i < model->steps(); ++i) {
        const double h = checkValue(o, i);
        if (h <= kConstraintTolerance) continue;
        worst = std::max(worst, h);
        if (missing && std::none_of(checks.begin(), checks.end(),
                                    [&](const CheckPoint& c) { return c.obstacle == o && c.step == i; }))
          missing->push_back({o, i});
      }
    }
    return worst;
  }

  // Input bounds that `plan` violates and that are not in the problem.
  void missingBounds(const Eigen::VectorXd& plan, std::vector<BoundRow>* missing) const {
    for (int i = 0; i < plan.size(); ++i) {
      const bool high = plan(i) > upper(i) + 1e-6, low = plan(i) < lower(i) - 1e-6;
      if (!high && !low) continue;
      const BoundRow row{i, high};
      if (std::none_of(boundRows.begin(), boundRows.end(),
                       [&](const BoundRow& b) { return b.index == row.index && b.upper == row.upper && !b.slew; }))
        missing->push_back(row);
    }
    for (int i = 3; i < plan.size(); ++i) {
      const double change = plan(i) - plan(i - 3), limit = slew(i % 3) + 1e-6;
      if (!(std::abs(change) > limit)) continue;
      const BoundRow row{i, change > 0.0, true};
      if (std::none_of(boundRows.begin(), boundRows.end(),
                       [&](const BoundRow& b) { return b.index == row.index && b.upper == row.upper && b.slew; }))
        missing->push_back(row);
    }
  }
  // The slew rows `plan` comes within `band` of its slew (a fraction) or beyond, not yet in the problem.
  void addNearSlewRows(const Eigen::VectorXd& plan, double band) {
    for (int i = 3; i < plan.size(); ++i) {
      const double change = plan(i) - plan(i - 3);
      if (!(std::abs(change) > (1.0 - band) * slew(i % 3))) continue;
      const BoundRow row{i, change > 0.0, true};
      if (std::none_of(boundRows.begin(), boundRows.end(),
                       [&](const BoundRow& b) { return b.index == row.index && b.upper == row.upper && b.slew; }))
        boundRows.push_back(row);
    }
  }
  // Whether `plan` keeps the slew between its periods.
  bool slewHolds(const Eigen::VectorXd& plan) const {
    for (int i = 3; i < plan.size(); ++i)
      if (std::abs(plan(i) - plan(i - 3)) > slew(i % 3) + 1e-6) return false;
    return true;
  }

  // Gap (m, in the P-metric) of check point (o, i) for the end positions last computed.
  double gap(int o, int i) const {
    const ControllerObstacle& ob = obstacles[o];
    const Vec3 d = endPositions.segment<3>(3 * i) - anchorAtStep(ob, i);
    if (ob.plane) return -checkOf(ob, i, d, chordAllowance);
    return std::sqrt(d.dot(ob.P.cwiseProduct(d))) - std::sqrt(squaredRadiusAt(ob, i, chordAllowance));
  }
};

namespace position_detail {

double objectiveThunk(unsigned n, const double* x, double* grad, void* data);
void constraintsThunk(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);
double reducedObjectiveThunk(unsigned k, const double* y, double* grad, void* data);
void reducedConstraintsThunk(unsigned m, double* result, unsigned k, const double* y, double* grad, void* data);
double secondsSince(std::chrono::steady_clock::time_point start);
// Lowers each quadric obstacle's radius at each end point to what the vehicle can keep when it is
// inside the inflated radius or heading into it faster than the inputs can stop: no more than a
// recovery plan reaches there (the plan pushing away along the obstacle's normal at the input
// bounds), and no more than the violation decayed at `recoveryRate` (1/s). So the problem is feasible
// by construction there. True when any was lowered (position_mpc_recovery.cpp, docs/estimation.md).
// Under the slew (`slewFrom`: the last command) the plan turns by pb.slew per period at most, and planes
// are relaxed too; `withinOnly`: only what the vehicle is within (docs/continuous-path.md).
bool relaxToReachable(PositionMpc::Problem& pb, const Vec3& vehicle, const Vec3& uMin, const Vec3& uMax,
                      double recoveryRate, const Vec3* slewFrom = nullptr, bool withinOnly = false);
// The side the last plan passes `o` on, kept from sample to sample (position_mpc_recovery.cpp).
Vec3 sideOfPlan(const Obstacle& o, const std::vector<Vec3>& plan, const Vec3& heading, double Ts, const Vec3& fallback);
bool solveContractionOnly(const Eigen::VectorXd& b, const Vec6& e, const Eigen::MatrixXd& C, double beta,
                          Eigen::VectorXd* w);

}  // namespace position_detail
}  // namespace mpc
