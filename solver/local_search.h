#pragma once
// Local search on round orders: intra-round two_opt and or_opt, inter-round
// relocate_low and swap_low, each an evaluate/apply pair (PyVRP's shape), driven by
// granular neighbour lists and a queue of nodes to look at (don't-look bits), so one
// descent scales to 1000 points.

#include <span>
#include <vector>

#include "solver/giant_tour.h"
#include "solver/rng.h"

namespace lookout::solver {

// The k nearest other nodes of every node (the base may be one), nearest first.
class Neighbours {
  public:
    Neighbours(const Instance& instance, int k);
    std::span<const int> of(int node) const;
    int k() const { return k_; }

  private:
    int k_ = 0;
    std::vector<int> lists_;  // node * k_ .. node * k_ + k_ - 1
};

// The search representation: one closed tour per round with the base at position 0,
// positions 1..size-1 the round's order, and the position of every node in every
// round (-1 where a low point flies in another round).
class Tours {
  public:
    Tours(const Instance& instance, const RoundOrders& orders);

    const Instance& instance() const { return *instance_; }
    int rounds() const { return static_cast<int>(tour_.size()); }
    // Nodes in the round's closed tour, base included.
    int size(int round) const { return static_cast<int>(tour_[idx(round)].size()); }
    // The node at a position in 0 .. 2 * size - 1, taken modulo size (size -> base).
    int at(int round, int position) const {
        const auto& tour = tour_[idx(round)];
        const auto p = idx(position);
        return tour[p < tour.size() ? p : p - tour.size()];
    }
    // Position of node in round, -1 when absent; the base is always at 0.
    int position(int round, int node) const { return pos_[idx(round)][idx(node)]; }
    bool contains(int round, int node) const { return position(round, node) >= 0; }
    int next(int round, int node) const { return at(round, position(round, node) + 1); }
    int prev(int round, int node) const { return at(round, position(round, node) + size(round) - 1); }
    // The round a low point flies in.
    int round_of_low(int node) const;
    // The round's order: positions 1..size-1.
    std::span<const int> order(int round) const {
        return {tour_[idx(round)].data() + 1, tour_[idx(round)].size() - 1};
    }
    // Plain length of the closed tour (no sortie cut).
    double tour_km(int round) const;
    RoundOrders orders() const;

    // Mutations the moves are made of; every one keeps the base at position 0.
    // Reverses the path from position `first` forward to position `last` (cyclic).
    void reverse_path(int round, int first, int last);
    // Moves positions first..first+length-1 (base excluded) to after position
    // `after` (outside the segment), reversed when asked.
    void move_segment(int round, int first, int length, int after, bool reversed);
    void erase(int round, int node);
    void insert_after(int round, int after_node, int node);
    // Takes positions first..first+length-1 (base excluded) out of a round.
    std::vector<int> erase_segment(int round, int first, int length);
    void insert_after(int round, int after_node, std::span<const int> nodes);
    // Copies one round's tour out and back in (to undo a rejected move).
    std::vector<int> save(int round) const { return tour_[idx(round)]; }
    void restore(int round, std::vector<int> tour);

  private:
    static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
    void reindex(int round, int from, int to);

    const Instance* instance_;
    std::vector<std::vector<int>> tour_;
    std::vector<std::vector<int>> pos_;
};

// Replaces edges (t[a], t[a+1]) and (t[b], t[b+1]) by (t[a], t[b]) and (t[a+1], t[b+1]).
struct TwoOpt {
    int round = 0;
    int a = 0;
    int b = 0;
};
double evaluate(const Tours& tours, const TwoOpt& move);
void apply(Tours& tours, const TwoOpt& move);

// Moves the segment at positions first..first+length-1 (1 <= length <= 3) of a round
// to between positions after and after+1, reversed when asked.
struct OrOpt {
    int round = 0;
    int first = 1;
    int length = 1;
    int after = 0;
    bool reversed = false;
};
double evaluate(const Tours& tours, const OrOpt& move);
void apply(Tours& tours, const OrOpt& move);

// Moves low point `node`, with the length - 1 low points that follow it in its round
// (length 1..3), into round `to_round` right after node `after` (the base or a point
// of that round), reversed when asked. A chain of low points often pays off only as a
// whole: moved one by one, the first step is a detour.
struct RelocateLow {
    int node = 0;
    int to_round = 0;
    int after = 0;
    int length = 1;
    bool reversed = false;
};
double evaluate(const Tours& tours, const RelocateLow& move);
void apply(Tours& tours, const RelocateLow& move);

// Exchanges low points u and w of different rounds: u goes into w's round after node
// u_after, w into u's round after node w_after. An `after` equal to the other point's
// predecessor puts the point in the other's place.
struct SwapLow {
    int u = 0;
    int w = 0;
    int u_after = 0;
    int w_after = 0;
};
double evaluate(const Tours& tours, const SwapLow& move);
void apply(Tours& tours, const SwapLow& move);

// Runs the moves to a local optimum. Without UAV limits that bind (Instance::has_limits)
// a move is taken when its plain tour delta is negative. With them a round costs its
// optimal sortie cut (split_km), so promising moves are applied, re-cut, and undone
// unless the true total drops: every accepted plan stays feasible after decode.
// Reusable across calls.
class LocalSearch {
  public:
    LocalSearch(const Instance& instance, int neighbour_count);

    // Improves `orders` in place (is_valid kept) and returns orders_km of the result.
    // The rng only orders the first look at the nodes.
    double run(RoundOrders& orders, Rng& rng);

    const Neighbours& neighbours() const { return neighbours_; }

  private:
    class Descent;
    const Instance& instance_;
    Neighbours neighbours_;
};

}  // namespace lookout::solver
