#pragma once
// The forests of bench/instances and their best known km (bench/best_known.json), read
// without the api layer so that solver tests can use them.

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "solver/forest.h"

namespace lookout::testing {

inline nlohmann::json read_bench_json(const std::string& relative) {
    const std::string path = std::string(LOOKOUT_SOURCE_DIR) + "/bench/" + relative;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    return nlohmann::json::parse(in);
}

inline solver::Coord bench_coord(const nlohmann::json& at) {
    if (at.contains("lon")) return {at["lon"].get<double>(), at["lat"].get<double>()};
    return {at["x"].get<double>(), at["y"].get<double>()};
}

// bench/instances/<name>.json as a Forest.
inline solver::Forest bench_forest(const std::string& name) {
    const nlohmann::json doc = read_bench_json("instances/" + name + ".json");
    solver::Forest forest;
    forest.name = doc.at("name").get<std::string>();
    forest.crs = doc.value("crs", "planar") == "wgs84" ? solver::Crs::wgs84 : solver::Crs::planar;
    forest.bases.front().at = bench_coord(doc.at("base"));
    forest.rounds = doc.at("rounds").get<int>();
    if (doc.contains("uav")) {
        const nlohmann::json& uav = doc["uav"];
        if (uav.contains("max_leg_km")) forest.uav.max_leg_km = uav["max_leg_km"].get<double>();
        if (uav.contains("max_sortie_km")) forest.uav.max_sortie_km = uav["max_sortie_km"].get<double>();
        if (uav.contains("speed_kmh")) forest.uav.speed_kmh = uav["speed_kmh"].get<double>();
    }
    for (const nlohmann::json& p : doc.at("points"))
        forest.points.push_back({p.at("name").get<std::string>(),
                                 p.at("level").get<std::string>() == "high" ? solver::Level::high : solver::Level::low,
                                 bench_coord(p)});
    return forest;
}

inline double best_known_km(const std::string& name) {
    return read_bench_json("best_known.json").at(name).at("total_km").get<double>();
}

}  // namespace lookout::testing
