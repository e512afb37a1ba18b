#pragma once
// Forests and plans shared by the renderer tests (GeoJSON, SVG, missions, KML).

#include <fstream>
#include <sstream>
#include <string>

#include "api/forest_json.h"
#include "solver/instance.h"
#include "solver/plan.h"
#include "solver/split.h"

namespace lookout::testing {

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

// A forest document of the repository, e.g. "bench/instances/case3-s01.json".
inline solver::Forest load_forest(const std::string& relative) {
    return api::parse_forest(read_text(std::string(LOOKOUT_SOURCE_DIR) + "/" + relative));
}

// A feasible plan without running a solver: every round visits all high points and
// the low points whose index is the round modulo `rounds`, in index order, cut into
// sorties by Split.
inline solver::Plan simple_plan(const solver::Forest& forest) {
    const solver::Instance instance(forest);
    solver::Plan plan;
    for (int r = 0; r < forest.rounds; ++r) {
        std::vector<int> order;
        for (int node = 1; node <= instance.point_count(); ++node)
            if (instance.is_high(node) || (node - 1) % forest.rounds == r) order.push_back(node);
        solver::Round& round = plan.rounds.emplace_back();
        for (auto& stops : solver::split_round(instance, order).sorties) round.sorties.push_back({stops, 0});
    }
    solver::evaluate(instance, plan);
    return plan;
}

// Two high and two low points in a 10 km square, planar, one sortie per round.
inline solver::Forest tiny_planar_forest() {
    solver::Forest forest;
    forest.name = "tiny <&> \"forest\"";
    forest.crs = solver::Crs::planar;
    forest.base = {0, 0};
    forest.rounds = 2;
    forest.points = {{"H1", solver::Level::high, {3, 4}},
                     {"H2", solver::Level::high, {8, 1}},
                     {"L1", solver::Level::low, {1, 9}},
                     {"L<2>", solver::Level::low, {9, 9}}};
    return forest;
}

}  // namespace lookout::testing
