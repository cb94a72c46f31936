#pragma once
// Core-internal helpers around NLopt's C API, shared by both MPCs.
#include <vector>

#include <Eigen/Core>
#include <nlopt.h>

#include "core/control/solver_options.hpp"

namespace mpc {

// Marks a solver callback. In the no-allocation test build (EIGEN_RUNTIME_NO_MALLOC defined,
// tests/core/CMakeLists.txt) Eigen asserts on any heap allocation while one is alive; elsewhere it
// is empty.
struct SolverCallbackScope {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  SolverCallbackScope() : previous(Eigen::internal::is_malloc_allowed()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~SolverCallbackScope() { Eigen::internal::set_is_malloc_allowed(previous); }
  bool previous;
#else
  ~SolverCallbackScope() {}  // user-provided, so that an unused-variable warning does not fire
#endif
};

// An optimiser of `n` variables for `options.algorithm`, with the local optimiser AUGLAG needs.
nlopt_opt createOptimizer(const SolverOptions& options, unsigned n);

// Central-difference gradient of a scalar function f(x) at x, x used as scratch and restored.
template <class Function>
void centralDifferenceGradient(Function f, double* x, unsigned n, double* grad) {
  for (unsigned i = 0; i < n; ++i) {
    const double xi = x[i], h = 1e-6 * (1.0 + (xi < 0 ? -xi : xi));
    x[i] = xi + h;
    const double up = f(x);
    x[i] = xi - h;
    const double down = f(x);
    x[i] = xi;
    grad[i] = (up - down) / (2.0 * h);
  }
}

// The same for a vector function of m values; grad is m x n row-major, as NLopt wants it.
template <class Function>
void centralDifferenceJacobian(Function f, double* x, unsigned n, unsigned m, double* grad, std::vector<double>& up,
                               std::vector<double>& down) {
  up.resize(m);
  down.resize(m);
  for (unsigned i = 0; i < n; ++i) {
    const double xi = x[i], h = 1e-6 * (1.0 + (xi < 0 ? -xi : xi));
    x[i] = xi + h;
    f(x, up.data());
    x[i] = xi - h;
    f(x, down.data());
    x[i] = xi;
    for (unsigned k = 0; k < m; ++k) grad[static_cast<size_t>(k) * n + i] = (up[k] - down[k]) / (2.0 * h);
  }
}

}  // namespace mpc
