#pragma once
// What each controller was asked at every sample of one closed-loop run, so that every solver
// configuration can be replayed on exactly the same problems.
#include <string>
#include <vector>

#include "core/control/position_mpc.hpp"
#include "core/control/reference.hpp"
#include "core/io/scenario.hpp"

namespace mpc_bench {

struct PositionInput {
  mpc::Vec6 X = mpc::Vec6::Zero();  // measured error [eps1; delta1]
  double t = 0.0;
  std::vector<mpc::Obstacle> known;  // the obstacles detected at that sample
  mpc::Vec3 lag = mpc::Vec3::Zero();  // the attitude lag the lag model was given
};

struct AttitudeInput {
  mpc::Mat3 R = mpc::Mat3::Identity();
  mpc::Vec3 omega = mpc::Vec3::Zero();
  mpc::Mat3 Rd = mpc::Mat3::Identity();
  mpc::Vec3 omegaD = mpc::Vec3::Zero();
  mpc::Vec3 omegaDotD = mpc::Vec3::Zero();
};

struct Recording {
  mpc::Scenario scenario;
  mpc::PolylineReference reference;
  std::vector<PositionInput> position;
  std::vector<AttitudeInput> attitude;
};

// Runs `scenario` in mpc::Simulation with the default solver options, recording what its
// controllers are asked at every sample.
Recording recordClosedLoop(const mpc::Scenario& scenario);

// The paper's scenario with `extra` more obstacles (spheres and vertical cylinders alternately)
// scattered deterministically beside the reference path, their centres 0.7-2.7 m off it and 1.5 m
// or more along it from the scenario's own obstacles: the near ones enter the problem's check
// points, none stands where the vehicle evades.
std::vector<mpc::Obstacle> scatteredObstacles(const mpc::Scenario& scenario, int extra);

}  // namespace mpc_bench
