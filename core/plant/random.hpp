#pragma once
// The one source of randomness of a run. Every draw comes from std::mt19937_64, whose output
// sequence the C++ standard fixes, seeded through std::seed_seq (also fixed by the standard) with
// the run's seed and a stream number; normal deviates are made here by Box-Muller rather than by
// std::normal_distribution, whose algorithm each standard library chooses. So a seed gives the
// same numbers with any conforming compiler, and each stream (turbulence, sensors, model error)
// stays the same whatever the others draw: switching sensor noise on does not change the gusts.
#include <cstdint>
#include <random>

#include "core/plant/so3.hpp"

namespace mpc {

enum class RandomStream : std::uint32_t { Turbulence = 1, Sensors = 2, ModelError = 3, Inertial = 4 };

class Rng {
 public:
  Rng(std::uint64_t seed, RandomStream stream);
  // Uniform in (0, 1]: never 0, so its logarithm is finite.
  double uniform();
  // Standard normal.
  double normal();
  Vec3 normal3() { return Vec3(normal(), normal(), normal()); }
  // +1 or -1 with equal probability.
  double sign() { return uniform() <= 0.5 ? -1.0 : 1.0; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool haveSpare_ = false;
};

}  // namespace mpc
