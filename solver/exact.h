#pragma once
// Proven optimum by dynamic programming over subsets (Held-Karp).

#include "solver/solve.h"

namespace lookout::solver {

// Largest forest (points) the exact solver accepts: about 170 MB and 0.5 s at 20.
inline constexpr int kExactMaxPoints = 20;
// The same when max_sortie_km (or a max_leg_km that some leg exceeds) can split a
// round into sorties: the best partition into sorties costs 3^(points - 1) steps.
inline constexpr int kExactMaxPointsWithSorties = 18;

// Throws InfeasibleInstance with a clear message when the instance is too large.
void require_exact_size(const Instance& instance);

SolveResult run_exact(const Instance& instance, const SolveOptions& options);

}  // namespace lookout::solver
