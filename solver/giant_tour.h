#pragma once
// The search representation every solver shares: one visiting order per round (node
// numbers, base excluded), cut into sorties by split_round() only when decoded.

#include <vector>

#include "solver/plan.h"

namespace lookout::solver {

using RoundOrders = std::vector<std::vector<int>>;

// Total km of the orders after the optimal sortie cut of each round.
double orders_km(const Instance& instance, const RoundOrders& orders);

// The plan the orders stand for: each round split into sorties, distances evaluated.
Plan decode(const Instance& instance, const RoundOrders& orders);

// The orders a plan flies: each round's sorties concatenated.
RoundOrders orders_of(const Plan& plan);

// True when every high node is once in every round and every low node once in all.
bool is_valid(const Instance& instance, const RoundOrders& orders);

}  // namespace lookout::solver
