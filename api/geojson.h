#pragma once
// GeoJSON (RFC 7946) views of forests and plans, and forests read from GeoJSON.

#include <nlohmann/json.hpp>
#include <string_view>

#include "api/forest_json.h"
#include "solver/plan.h"

namespace lookout::api {

// A forest from a FeatureCollection of Point features: one with properties.role =
// "base", the others with properties.name and properties.level; optional foreign
// members / collection properties "name", "rounds", "uav" and "crs" ("planar-km" for
// planar coordinates in km, otherwise [lon, lat] WGS84). Throws ValidationError (400 for
// malformed input, 422 for unplannable forests) with pointers into the GeoJSON body.
solver::Forest parse_forest_geojson(std::string_view text, const InputLimits& limits = {});

// The base and the points as Point features (properties role, name, level).
nlohmann::json forest_to_geojson(const solver::Forest& forest);

enum class GeoLayer { all, points, sorties };

// One LineString per sortie (properties round, sortie, distance_km; base -> stops ->
// base) and Point features for the base and each stop (properties round, order);
// `layer` keeps one geometry type only. wgs84: [lon, lat]; planar: [x, y] in km with
// the foreign member "crs": "planar-km".
nlohmann::json plan_to_geojson(const solver::Forest& forest, const solver::Plan& plan, GeoLayer layer = GeoLayer::all);

}  // namespace lookout::api
