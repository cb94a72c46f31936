#pragma once
// Dryden turbulence (MIL-F-8785C section 3.7, MIL-HDBK-1797 appendix A), one velocity component
// per filter, as the output of the model's shaping filter driven by white noise and discretised
// exactly for the sample time: the sampled sequence has exactly the model's variance and
// autocorrelation at every multiple of the sample time, whatever its size against the
// correlation time (the process starts in its stationary distribution).
//   longitudinal (u):        R(tau) = sigma^2 exp(-V tau / L)
//   lateral, vertical (v, w): R(tau) = sigma^2 (1 - V tau / (2 L)) exp(-V tau / L)
// with V the airspeed scale (frozen-turbulence hypothesis: tau = distance / V).
#include <Eigen/Core>

#include "core/plant/random.hpp"

namespace mpc {

enum class DrydenForm { Longitudinal, Transverse };

class DrydenFilter {
 public:
  DrydenFilter() = default;
  // sigma (m/s) >= 0, length (m) > 0, airspeed (m/s) > 0, sampleTime (s) > 0.
  DrydenFilter(DrydenForm form, double sigma, double length, double airspeed, double sampleTime);

  // Draws the initial state from the stationary distribution; call once before step().
  void start(Rng& rng);
  // The current output (m/s), then advances by one sample time.
  double step(Rng& rng);

  // The model's autocorrelation at lag tau (s), for the tests and the documentation.
  double autocorrelation(double tau) const;
  double timeConstant() const { return T_; }

 private:
  using Mat2 = Eigen::Matrix2d;
  using Vec2 = Eigen::Vector2d;
  DrydenForm form_ = DrydenForm::Longitudinal;
  double sigma_ = 0.0;
  double T_ = 1.0;                       // L / V, s
  Mat2 Ad_ = Mat2::Zero();               // state transition over one sample
  Mat2 noiseFactor_ = Mat2::Zero();      // lower Cholesky factor of the sampled noise covariance
  Mat2 stationaryFactor_ = Mat2::Zero(); // of the stationary covariance
  Vec2 output_ = Vec2::Zero();           // y = output_ . x has variance sigma^2
  Vec2 x_ = Vec2::Zero();
};

}  // namespace mpc
