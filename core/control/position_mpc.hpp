#pragma once
// The position contractive MPC of the paper's eq. (5)-(14), with obstacle avoidance by penalty
// terms (eq. 22) or state constraints (eq. 23).
//
// The error model (6) is linear, X' = A X + B u, and its 2x2 block squares to zero, so the
// zero-order-hold discretisation is exact and closed form (docs/controllers.md, "Position MPC").
// The cost of (9) is therefore a fixed quadratic form U'HU + 2U'F X0 + X0'C0 X0, integrated
// exactly with 3-point Gauss-Legendre per period, and every predicted position is an affine map of
// the control sequence U = [u_0; ...; u_{Pp-1}] (3 Pp variables). All of that is precomputed here.
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/control/controller_params.hpp"
#include "core/plant/obstacle.hpp"
#include "core/plant/shapes.hpp"
#include "core/control/reference.hpp"
#include "core/control/solver_options.hpp"
#include "core/control/solver_status.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

class PositionMpcModel {
 public:
  // `lagTime` per axis (s): the commands reach the model through a first-order lag of that time
  // constant, the attitude loop's (LagModel::Filtered; 0: at once, the paper's model). Every map
  // of U below is then of the commands; known input sequences (lag, disturbance) are of the
  // realised input, and predictState takes U as realised. `lagShare`: the lag's mean share of a
  // new command over its own period (fitAttitudeLag; 0: the first-order lag's own).
  PositionMpcModel(double mass, const PositionMpcParams& params, double sampleTime, const Vec3& lagTime = Vec3::Zero(),
                   double lagShare = 0.0);

  int steps() const { return steps_; }
  int size() const { return 3 * steps_; }
  double sampleTime() const { return sampleTime_; }
  const Mat6& A() const { return A_; }
  const Mat6& Ad() const { return Ad_; }
  const Eigen::Matrix<double, 6, 3>& Bd() const { return Bd_; }

  // X at time tau in [0, Pp*Ts] after X0 under the piecewise-constant sequence U (exact).
  Vec6 predictState(const Vec6& X0, const Eigen::VectorXd& U, double tau) const;

  // Quadratic tracking cost of eq. (9) (with the S-term), and optionally its gradient.
  double trackingCost(const Eigen::Ref<const Eigen::VectorXd>& U, const Vec6& X0, double* gradient) const;
  // The unconstrained minimiser of trackingCost: U = K X0, K = -H^-1 F = -T T' F.
  Eigen::MatrixXd unconstrainedGain() const { return -T_ * whiteLinear_; }

  // Whitened variables w = L^T U with H = L L^T: the tracking cost becomes w'w + 2 w' (b X0) + c,
  // whose Hessian is the identity SLSQP starts from, so its first step is already Newton's.
  // U = whitening() w; the *White maps are the maps above composed with whitening().
  const Eigen::MatrixXd& whitening() const { return T_; }
  // Row i: U_i - U_(i-3) in w (T's rows differenced; row 0-2 zero), the command slew's rows. Kept
  // with the model: forming it at each sample was a tenth of a slew-limited run's instructions.
  const Eigen::MatrixXd& commandChangesWhite() const { return commandChangesWhite_; }
  Eigen::MatrixXd choleskyFactorTransposed() const;  // Lt = T^-1, formed from the axes' blocks
  const Eigen::MatrixXd& whiteLinear() const { return whiteLinear_; }  // T^T F
  const Eigen::MatrixXd& endPositionMapWhite() const { return endMapWhite_; }
  // Only the penalty terms use the nodes' whitened map: prepareQuadratureNodes() forms it (a
  // quarter of the construction's work and memory) the first time a penalty problem is set up.
  void prepareQuadratureNodes();
  const Eigen::MatrixXd& nodePositionMapWhite() const { return nodeMapWhite_; }
  const Eigen::MatrixXd& contractionMapWhite(int remaining) const { return contractionMapWhite_[remaining]; }
  const Mat6& constantCost() const { return C0_; }

  // Known exogenous offsets D_i of the predicted state (the error jumps where the reference
  // velocity changes) add sum_i periodLinear(i) D_i to the linear term F X0 of the cost
  // (period i's nodes are offset by (I + A s) D_i); addPeriodOffsetTerm adds one such term.
  Eigen::MatrixXd periodLinear(int period) const;
  void addPeriodOffsetTerm(int period, const Vec6& offset, Eigen::VectorXd& linear) const;
  // T' v, T w and Lt U, each axis on its own entries (T is block-diagonal in the axes), a third of the
  // dense products' work. H^-1 = T T': the unconstrained plan is -T b for the linear term b.
  Eigen::VectorXd whiteningTransposedTimes(const Eigen::VectorXd& v) const;
  Eigen::VectorXd unwhiten(const Eigen::VectorXd& w) const;  // U = T w
  Eigen::VectorXd whiten(const Eigen::VectorXd& U) const;    // w = Lt U

  // Position error eps1 at the end of period i (i = 0..Pp-1) is endPositionFree X0 +
  // endPositionMap U, rows 3i..3i+2 of these stacked matrices.
  Eigen::MatrixXd endPositionMap() const;
  const Eigen::MatrixXd& endPositionFree() const { return endFree_; }
  // The same at the Gauss-Legendre nodes (3 per period), with their times and weights.
  Eigen::MatrixXd nodePositionMap() const;
  const Eigen::MatrixXd& nodePositionFree() const { return nodeFree_; }
  const std::vector<double>& nodeTimes() const { return nodeTimes_; }
  const std::vector<double>& nodeWeights() const { return nodeWeights_; }

  // Nominal state at the end of the contraction period when `remaining` controls are left:
  // X(t_{k+1}) = Ad^remaining X + contractionMap(remaining) U (only the first 3*remaining
  // columns); contractionResponse is that second term, by the recursion.
  const Mat6& contractionFree(int remaining) const { return contractionFree_[remaining]; }
  Eigen::MatrixXd contractionMap(int remaining) const;
  Vec6 contractionResponse(int remaining, const Eigen::VectorXd& U) const;
  // The realised input of the commands U (from a realised input of zero), per period; U itself on
  // an axis without a lag.
  // Only the first `periods` are filtered (the rest are U's).
  Eigen::VectorXd realisedInputs(const Eigen::VectorXd& U, int periods = std::numeric_limits<int>::max()) const;
  const Vec3& lagTime() const { return lagTime_; }
  double lagShare() const { return lagShare_; }
  // The realised input at the start's weight in period i's mean on `axis`: c rho^i, the complement
  // of the filter's row sums (0 on an axis without a lag).
  double startShare(int axis, int period) const;

  // A known input sequence D added to U whose period i is f_i d (the attitude lag of the lag
  // model) enters through these maps applied to D, each a (rows x 3) matrix times d: the tracking
  // part of the Hessian (H minus the S-term; its product with D adds to the linear term F X0),
  // the end positions, the nodes' positions and the contraction's end state for each remaining.
  struct PeriodComposition {
    Eigen::MatrixXd cost, end, node;
    std::vector<Eigen::Matrix<double, 6, 3>> contraction;
  };
  // With `inputWeight` the cost map is the whole Hessian's: for a disturbance the S-term weighs
  // u + d, the total force asked of the thrust, so that a held d is countered exactly (u = -d).
  PeriodComposition composeOverPeriods(const Eigen::VectorXd& factors, bool inputWeight = false) const;
  // A known sequence of realised input D (interleaved as U; the lagged axes' entries are used):
  // adds its share of the cost's linear term, of the end positions and (given) of the nodes'; and
  // the contraction's end state it causes with `remaining` controls left.
  void addRealisedSequence(const Eigen::VectorXd& D, Eigen::VectorXd& linear, Eigen::VectorXd& endOffsets,
                           Eigen::VectorXd* nodeOffsets) const;
  Vec6 realisedContraction(int remaining, const Eigen::VectorXd& D) const;

  // The maps not needed at every sample are kept per axis only (a third of the memory, every
  // page of which is a fault on first touch) and the interleaved ones above are formed on demand;
  // the whitening's blocks T and Lt are kept too, for the products axis by axis.
  // The maps of one axis: its Pp controls, its states (p, v), its rows of the stacked maps.
  struct AxisMaps {
    Eigen::MatrixXd H, Hq, F, T, Lt, endMap, nodeMap;
    std::vector<Eigen::MatrixXd> contractionMap, periodLinear;
    Eigen::MatrixXd realisedHq, realisedEnd, realisedNode, filter;  // with an input lag, else empty
    std::vector<Eigen::MatrixXd> realisedContraction;
  };

 private:
  int steps_;
  double sampleTime_;
  Vec3 lagTime_ = Vec3::Zero();
  double lagShare_ = 0.0;
  Mat6 A_, Ad_;
  Eigen::Matrix<double, 6, 3> Bd_;
  Mat6 C0_;
  Eigen::MatrixXd endFree_, nodeFree_;
  std::vector<double> nodeTimes_, nodeWeights_;
  std::vector<Mat6> contractionFree_;
  Eigen::MatrixXd T_, whiteLinear_, endMapWhite_, nodeMapWhite_, commandChangesWhite_;
  AxisMaps axes_[3];
  std::vector<Eigen::MatrixXd> contractionMapWhite_;
};

struct PositionMpcResult {
  Vec3 u = Vec3::Zero();
  SolveStatus status = SolveStatus::ClosedForm;
  bool contractionOk = true;  // the contraction of eq. (9) holds for the applied plan
  double L1 = 0.0;            // of the measured error
  double L1Bound = 0.0;       // alpha1 * L1(X_k), floored (docs/controllers.md)
  int evaluations = 0;
  double maxObstacleViolation = 0.0;  // m^2 in the P-metric, 0 when all constraints hold
  // Why the contraction is released at this sample (Held when it is not): the reason of the
  // release in this contraction period, or Solver when the applied plan misses it unreleased.
  ContractionRelease release = ContractionRelease::Held;
  // Solved and verified, or shown infeasible and its best effort found, by the SQP step
  // (core/control/position_sqp.hpp); NLopt not called.
  bool fastPath = false;
};

class PositionSqp;

// The model's lag time per axis: the attitude loop's on the horizontal axes under
// LagModel::Filtered (the thrust's magnitude, the vertical, acts at once), else none.
Vec3 filteredLagTime(const PositionMpcParams& params, double attitudeLagTime);

class PositionMpc {
 public:
  // `attitudeLagTime` and `attitudeLagShare` as setAttitudeLagTime, known at construction so that
  // the model is built once.
  PositionMpc(const VehicleParams& vehicle, const PositionMpcParams& params, double sampleTime,
              double attitudeLagTime = 0.0, double attitudeLagShare = 0.0);
  ~PositionMpc();

  // Weights, bounds, alpha and margins apply from the next solve; a new horizon or k1 rebuilds
  // the model and restarts the contraction period.
  void setParams(const PositionMpcParams& params);
  const PositionMpcParams& params() const { return params_; }
  const PositionMpcModel& model() const { return model_; }
  // Algorithm and gradients for NLopt (the benchmark's alternatives); apply from the next solve.
  void setSolverOptions(const SolverOptions& options) { options_ = options; }
  const SolverOptions& solverOptions() const { return options_; }
  // Forget the warm start and start a new contraction period at the next solve.
  void reset();

  // One sample: X is the measured error [eps1; delta1] at time t. `obstacles` are the detected ones.
  // `lag` is the measured attitude lag d of eq. (7), used as params().lagModel says.
  // `disturbance` is an estimated force disturbance over k1 (the same input channel as the lag),
  // held over the horizon: offset-free MPC (docs/estimation.md).
  PositionMpcResult solve(const Vec6& X, double t, const PolylineReference& reference,
                          const std::vector<Obstacle>& obstacles, AvoidanceMode mode,
                          const Vec3& lag = Vec3::Zero(), const Vec3& disturbance = Vec3::Zero());
  // Rate (1/s) at which the Decaying lag model lets the lag fade: the attitude loop's lambda.
  void setLagDecayRate(double rate) {
    lagDecayRate_ = rate;
    lagMaps_.valid = false;
    residualMaps_.valid = false;
  }
  // The attitude loop's mean delay (s, attitudeLagTime): the Filtered lag model's time constant
  // of the horizontal axes (the thrust's magnitude, the vertical, acts at once). `periodShare`:
  // its mean share of a new command over the command's own period (fitAttitudeLag; 0: the
  // first-order lag's own).
  void setAttitudeLagTime(double seconds, double periodShare = 0.0);
  double attitudeLagTime() const { return attitudeLagTime_; }
  // Filtered: how far the attitude loop is past the filter in the k-th period after a unit step
  // of the command (its mean, `periodOvershoot[k - 1]`) and at that period's end
  // (`sampleOvershoot[k - 1]`), fitAttitudeLag's; the steps sent in the last periods then carry
  // it over the horizon as a known realised sequence (empty: none).
  void setAttitudeOvershoot(std::vector<double> periodOvershoot, std::vector<double> sampleOvershoot) {
    periodOvershoot_ = std::move(periodOvershoot);
    sampleOvershoot_ = std::move(sampleOvershoot);
    if (pastSteps_.size() != periodOvershoot_.size()) pastSteps_.assign(periodOvershoot_.size(), Vec3::Zero());
  }
  // How far (rad) the attitude loop turns the thrust in one period (attitudeTurnPerPeriod): each
  // horizontal command of the plan then changes by at most that turn's share of the hover thrust
  // over k1 from one period to the next, the first from the one applied last; infinite or zero:
  // no limit (command_slew "none", the paper's).
  void setAttitudeTurn(const Vec3& radians) { attitudeTurn_ = radians; }
  Vec3 commandSlew() const;

  // How far the controller's copy of each obstacle is moved away from the preferred side of
  // evasion (and grown by as much), at least 1 mm: the simulation sets the chance margin here at
  // each sample, so that the estimate's noise does not flip the side (docs/estimation.md).
  void setTieBreakShift(double metres);

  // The ground, ceiling and inclusion fences, enforced in constraint mode from the next solve.
  void setWorld(const WorldLimits& world);
  const WorldLimits& world() const { return world_; }

  // Inertial positions predicted by the last solve at the end of each period of the horizon.
  const std::vector<Vec3>& predictedPositions() const { return predicted_; }
  // The full plan of the last solve.
  const Eigen::VectorXd& plan() const { return plan_; }

  // The NLopt problem of the last solve, in whitened variables w (U = model().whitening() w),
  // with the constraints that solve used: for tests of the gradients and for benchmarks.
  int lastConstraintCount() const;
  double lastObjective(const Eigen::VectorXd& w, Eigen::VectorXd* gradient);
  Eigen::VectorXd lastConstraints(const Eigen::VectorXd& w, Eigen::MatrixXd* jacobian);

  struct Problem;  // solver-callback data, defined in position_mpc_problem.hpp

 private:
  struct Sample;  // one solve's working data, defined in the .cpp
  // The steps of solve(), in order.
  void prepareProblem(const Vec6& X, AvoidanceMode mode);
  void exogenousOffsets(Sample& s, double t, const PolylineReference& reference, const Vec3& lag);
  void contractionBookkeeping(Sample& s, const Vec6& X);
  void controllerObstacles(Sample& s, const Vec6& X, double t, const PolylineReference& reference,
                           const std::vector<Obstacle>& obstacles, AvoidanceMode mode);
  bool exactShortcuts(Sample& s);
  void chooseActiveSet(Sample& s);
  void slsqpRounds(Sample& s);
  void classify(Sample& s);
  void release(ContractionRelease reason);
  // The mission world's checks (position_mpc_world.cpp).
  struct WorldContext {
    Vec3 vehicle = Vec3::Zero();
    std::vector<Vec3> planPoints;  // the end points the supporting planes are made at
    std::vector<Vec3> referencePoints;  // the reference there
    double t = 0.0, horizon = 0.0, insideTolerance = 0.0;
    // How far from the vehicle the previous plan's and the reference's end points reach: a still
    // part farther than this plus the margin gets one plane for every end point (the broad phase).
    double reach = 0.0;
    const PolylineReference* reference = nullptr;
    bool* inside = nullptr;  // set when the vehicle is deeper than the tolerance inside a margin
  };
  // A face a part may be left through (a disc's side is curved: its plane is taken at a point).
  struct Face {
    bool radial = false;
    SupportPlane plane;
    SupportPlane at(const ConvexPart& part, const Vec3& p) const { return radial ? part.sidePlane(p) : plane; }
  };
  void worldObstacles(const std::vector<Obstacle>& obstacles, AvoidanceMode mode, const WorldContext& c);
  void worldChecks(const std::vector<Obstacle>& obstacles, AvoidanceMode mode, const WorldContext& c);
  void addPartChecks(const ConvexPart& part, const Vec3& velocity, double margin, const WorldContext& c);
  void addFixedPlane(const SupportPlane& plane, double margin, const WorldContext& c);
  bool admissible(const Vec3& x, double margin) const;
  const std::vector<ConvexPart>& partsOf(const Obstacle& o);
  Face escapeFace(const ConvexPart& part, const Vec3& velocity, const std::vector<Vec3>& p,
                  const std::vector<int>& inside, double margin, const WorldContext& c);

  VehicleParams vehicle_;
  PositionMpcParams params_;
  SolverOptions options_;
  double sampleTime_;
  PositionMpcModel model_;
  Eigen::VectorXd plan_;
  bool havePlan_ = false;
  int periodStep_ = 0;          // j: samples elapsed in the current contraction period
  Vec6 periodStartError_ = Vec6::Zero();
  Vec6 nominalError_ = Vec6::Zero();  // X-check of eq. (12)
  ContractionRelease released_ = ContractionRelease::Held;  // this period's release, if any
  double lagDecayRate_ = 1.0;
  double attitudeLagTime_ = 0.0;
  double attitudeLagShare_ = 0.0;
  Vec3 attitudeTurn_ = Vec3::Zero();
  // The slew's rows and the first control's bounds; whether no plan within the slew meets the
  // contraction (position_mpc_slew.cpp).
  void limitSlew();
  void widenSlew(double factor);  // the slew times `factor`, the first control's bounds from it
  // After a release whose plan still misses an obstacle: the slew widened and `solveFrom` run
  // again from U; whether the obstacles hold now (true, untouched, when they did or no slew is on).
  // `before`: the release made at this sample, if any (what released_ was before it): taken back
  // when a plan within the wider slew keeps the contraction with the obstacles.
  bool obstaclesWithinWiderSlew(Eigen::VectorXd& U, const Eigen::VectorXd& warm,
                                const std::function<void(Eigen::VectorXd&)>& solveFrom,
                                const ContractionRelease* before = nullptr);
  bool contractionOutOfSlew() const;
  std::pair<Vec3, Vec3> freeFirstBounds_;
  Vec3 lastU_ = Vec3::Zero();  // the command applied over the last period (Filtered)
  Vec3 modelLagTime() const;   // filteredLagTime of the present settings
  // Filtered (position_mpc_lag.cpp): the reference's feed-forward (m/k1) a_d goes to the attitude
  // loop with each command and is realised through the same lag. The start of the realised ask
  // the model knows is the filter's own state, run on the asks sent (horizontal); what it misses
  // of the measured one (the last command plus d plus its feed-forward: the attitude loop's sag
  // and overshoot, which no first-order lag has) fades at lambda, as the Decaying model lets d.
  Vec3 lastFeedForward_ = Vec3::Zero();  // sent with the last command
  Vec3 filterState_ = Vec3::Zero();
  std::vector<double> periodOvershoot_, sampleOvershoot_;
  std::vector<Vec3> pastSteps_;  // the steps of u + f sent, the last first (setAttitudeOvershoot)
  Vec3 lastSent_ = Vec3::Zero();  // u + f sent last
  Vec3 feedForward(double t, const PolylineReference& reference) const;
  struct FilteredStart {
    Vec3 start = Vec3::Zero();       // the filter's state: its share fades at 1 / lag time
    Vec3 residual = Vec3::Zero();    // what it misses of the measured realised ask
    Eigen::VectorXd feedForwardLag;  // what the feed-forward's lag takes off the realised input (as U)
  };
  FilteredStart filteredStart(double t, const PolylineReference& reference, const Vec3& lag) const;
  // The residual's and the feed-forward lag's share of the cost's linear term, of the problem's
  // end (and node) offsets and of the first period; and of the contraction's end state.
  void addFilteredTerms(const FilteredStart& f, Eigen::VectorXd& linear, Vec6& firstOffset);
  Vec6 filteredContraction(const FilteredStart& f, int remaining);
  void advanceFilter(double t, const PolylineReference& reference, const Vec3& u);
  double tieBreakShift_ = 1e-3;
  // The lag model's input sequence is D = (f_0 d, ..., f_Pp-1 d): the maps of D, applied at every
  // sample, are those of d alone composed with the factors f_i, formed once for the rate.
  struct LagMaps {
    bool valid = false;
    Eigen::VectorXd factors;                                // f_i
    Eigen::MatrixXd cost, end, node;                        // PositionMpcModel::composeOverPeriods
    std::vector<Eigen::Matrix<double, 6, 3>> contraction;   // for each remaining
  };
  const LagMaps& lagMaps();
  LagMaps lagMaps_;
  const LagMaps& residualMaps();
  LagMaps residualMaps_;

  // The held disturbance's maps (factors 1, the S-term in the cost map), formed on first use.
  const LagMaps& disturbanceMaps();
  void composeMaps(LagMaps& maps, bool inputWeight) const;  // from maps.factors
  LagMaps disturbanceMaps_;
  std::vector<Vec3> predicted_;
  WorldLimits world_;
  std::vector<FenceConstraints> fences_;
  // The escape face of each part passed now and at the last sample, by the part's place at t = 0
  // (first corner or centre, bottom, top): kept while the part is being passed.
  std::vector<std::pair<Eigen::Vector4d, Face>> escapes_, nextEscapes_;
  // Each obstacle's convex parts, kept from sample to sample while its geometry is unchanged
  // (cutting a footprint allocates and was a third of the world checks' cost).
  struct CachedParts {
    Obstacle obstacle;
    std::vector<ConvexPart> parts;
  };
  std::vector<CachedParts> partsCache_, nextPartsCache_;
  std::unique_ptr<Problem> problem_;
  std::unique_ptr<PositionSqp> sqp_;
};

}  // namespace mpc
