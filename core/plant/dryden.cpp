#include "core/plant/dryden.hpp"

#include <algorithm>
#include <cmath>

namespace mpc {

DrydenFilter::DrydenFilter(DrydenForm form, double sigma, double length, double airspeed, double sampleTime)
    : form_(form), sigma_(sigma), T_(length / airspeed) {
  const double h = sampleTime, T = T_, decay = std::exp(-h / T);
  if (form == DrydenForm::Longitudinal) {
    // First-order Gauss-Markov: x' = -x/T + w. Exactly x_{k+1} = e^{-h/T} x_k + n_k with
    // Var n = 1 - e^{-2h/T} for a unit stationary variance.
    Ad_(0, 0) = decay;
    noiseFactor_(0, 0) = std::sqrt(std::max(0.0, 1.0 - decay * decay));
    stationaryFactor_(0, 0) = 1.0;
    output_ = Vec2(sigma, 0.0);
    return;
  }
  // Transfer function (1 + sqrt(3) T s) / (1 + T s)^2 in controllable form:
  // x1' = x2, x2' = -x1/T^2 - 2 x2/T + w, y = x1 + sqrt(3) T x2.
  // A + I/T = N squares to zero, so e^{A s} = e^{-s/T} (I + s N) and e^{A s} b = e^{-s/T} [s, 1 - s/T].
  const Mat2 N = (Mat2() << 1.0 / T, 1.0, -1.0 / (T * T), -1.0 / T).finished();
  Ad_ = decay * (Mat2::Identity() + h * N);
  // Sampled noise covariance: integral over [0, h] of e^{-2s/T} [s, 1 - s/T]^T [s, 1 - s/T] ds,
  // from I_n = integral of s^n e^{-c s} = (n I_{n-1} - h^n e^{-c h}) / c with c = 2/T.
  const double c = 2.0 / T, e = std::exp(-c * h);
  const double I0 = (1.0 - e) / c, I1 = (I0 - h * e) / c, I2 = (2.0 * I1 - h * h * e) / c;
  const double q00 = I2, q01 = I1 - I2 / T, q11 = I0 - 2.0 * I1 / T + I2 / (T * T);
  noiseFactor_(0, 0) = std::sqrt(q00);
  noiseFactor_(1, 0) = q01 / noiseFactor_(0, 0);
  noiseFactor_(1, 1) = std::sqrt(std::max(0.0, q11 - noiseFactor_(1, 0) * noiseFactor_(1, 0)));
  // Stationary covariance of the continuous filter (the exact sampling keeps it):
  // diag(T^3 / 4, T / 4), so Var y = T^3/4 + 3 T^2 T/4 = T^3.
  stationaryFactor_(0, 0) = std::sqrt(T * T * T / 4.0);
  stationaryFactor_(1, 1) = std::sqrt(T / 4.0);
  output_ = Vec2(1.0, std::sqrt(3.0) * T) * (sigma / std::sqrt(T * T * T));
}

void DrydenFilter::start(Rng& rng) {
  const double n0 = rng.normal();
  const double n1 = form_ == DrydenForm::Transverse ? rng.normal() : 0.0;
  x_ = stationaryFactor_ * Vec2(n0, n1);
}

double DrydenFilter::step(Rng& rng) {
  const double y = output_.dot(x_);
  const double n0 = rng.normal();
  const double n1 = form_ == DrydenForm::Transverse ? rng.normal() : 0.0;
  x_ = Ad_ * x_ + noiseFactor_ * Vec2(n0, n1);
  return y;
}

double DrydenFilter::autocorrelation(double tau) const {
  const double r = std::abs(tau) / T_;
  const double shape = form_ == DrydenForm::Longitudinal ? std::exp(-r) : (1.0 - 0.5 * r) * std::exp(-r);
  return sigma_ * sigma_ * shape;
}

}  // namespace mpc
