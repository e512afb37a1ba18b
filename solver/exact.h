#pragma once
// Proven optimum by dynamic programming over subsets (Held-Karp).

#include "solver/solve.h"

namespace lookout::solver {

// Largest forest (points) the exact solver accepts.
inline constexpr int kExactMaxPoints = 20;

// Throws InfeasibleInstance with a clear message when the instance is too large.
void require_exact_size(const Instance& instance);

SolveResult run_exact(const Instance& instance, const SolveOptions& options);

}  // namespace lookout::solver
