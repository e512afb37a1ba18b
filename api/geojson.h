#pragma once
// GeoJSON (RFC 7946) views of forests and plans, and forests read from GeoJSON.

#include <nlohmann/json.hpp>
#include <string_view>

#include "api/forest_json.h"
#include "solver/plan.h"

namespace lookout::api {

// A forest from a FeatureCollection of Point features: one with properties.role =
// "base", the others with properties.name and properties.level (role "point" or absent);
// positions may carry a third value (altitude, ignored). The collection's "name",
// "rounds" and "uav" are read as foreign members or from a collection-level
// "properties" object (name defaults to "GeoJSON forest"); "crs": "planar-km" means
// [x, y] in km, otherwise [lon, lat] WGS84. Unknown members are refused. Throws
// ValidationError (400 for malformed input, 422 for unplannable forests, via
// check_plannable) with pointers into the GeoJSON body ("/features/3/properties/name",
// "/features/3/geometry/coordinates/1").
solver::Forest parse_forest_geojson(std::string_view text, const InputLimits& limits = {});

// The base and the points as Point features (properties role "base" | "point", name,
// level), with name, rounds and uav as foreign members; parse_forest_geojson reads it back.
nlohmann::json forest_to_geojson(const solver::Forest& forest);

enum class GeoLayer { all, points, sorties };

// One LineString per sortie (properties round, sortie, distance_km, stops and
// flight_minutes when the speed is known; base -> stops -> base) and Point features for
// the base (role "base") and each stop (role "stop", name, level, round, sortie, order =
// 1-based position in its sortie; a high point appears once per round);
// `layer` keeps one geometry type only. wgs84: [lon, lat]; planar: [x, y] in km with
// the foreign member "crs": "planar-km".
nlohmann::json plan_to_geojson(const solver::Forest& forest, const solver::Plan& plan, GeoLayer layer = GeoLayer::all);

}  // namespace lookout::api
