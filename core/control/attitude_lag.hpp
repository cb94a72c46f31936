#pragma once
// How long the attitude loop takes to realise a new thrust direction: the position loop's
// prediction of its own input lag (LagModel::Filtered, docs/continuous-path.md).
#include "core/control/controller_params.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

// The attitude MPC with these settings, on this vehicle, against a step of the desired attitude
// as the position loop makes one at a sample (Rd's rate by backward differences, as in the
// simulation): the time constant of the first-order lag that leaves as much of the step at the
// next sample, where the next plan starts. The loop's feed-forward does most of a step within that
// period, then overshoots and creeps back, which a longer fit would average into a lag the next
// plans do not see (measured on random settings: docs/continuous-path.md). `tilt`: the step, rad.
double attitudeLagTime(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime, double tilt);

// The same step, two figures of it: `time` as attitudeLagTime, and `periodShare`, the share of the
// step the loop realises on average over the step's own period (what the position integrates over
// that period). The loop builds its rate up first (the share grows about as t^2), so the mean is
// well below the exponential's 1 - (1 - e^{-Ts/tau}) tau / Ts of the same end share (0 when the
// step gives none: the exponential's own is then taken).
// `periodOvershoot[k - 1]` and `sampleOvershoot[k - 1]`, k = 1..kOvershootPeriods: how far the
// loop is past the filter in the k-th period after the step's own (its mean against the filter's
// 1 - c rho^k, c = 1 - periodShare) and at that period's end (against 1 - rho^(k + 1)), Rd held,
// its rate's backward differences as the simulation takes them. The loop's rate feed-forward
// overshoots a step by a fifth for two periods, which the filter has not (all 0 without a share).
constexpr int kOvershootPeriods = 2;
struct AttitudeLagFit {
  double time = 0.0;
  double periodShare = 0.0;
  double periodOvershoot[kOvershootPeriods] = {};
  double sampleOvershoot[kOvershootPeriods] = {};
};
AttitudeLagFit fitAttitudeLag(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime, double tilt);

// How far (rad) the attitude loop can turn the thrust direction in one period and stop, about
// either horizontal body axis: gamma_max Ts^2 / I, at the attitude MPC's bounds on the torque
// beyond its feed-forward (bang-bang, half the period each way). The horizontal commands' largest
// change per period follows (command_slew "attitude"); the vertical's is infinite (the thrust's
// magnitude acts at once).
Vec3 attitudeTurnPerPeriod(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime);

}  // namespace mpc
