#include "api/forest_json.h"

#include "geo/crs.h"
#include "solver/reachability.h"

namespace lookout::api {
namespace {

using solver::Crs;

struct AxisNames {
    const char* x;
    const char* y;
};
AxisNames axes(Crs crs) { return crs == Crs::wgs84 ? AxisNames{"lon", "lat"} : AxisNames{"x", "y"}; }

std::optional<solver::Coord> read_coord(FieldReader& reader, const json& object, const std::string& pointer,
                                        const CoordFrame& frame) {
    const AxisNames names = axes(frame.crs);
    auto x = reader.number(object, pointer, names.x, true);
    auto y = reader.number(object, pointer, names.y, true);
    if (!x || !y) return std::nullopt;
    return solver::Coord{*x * frame.unit_km, *y * frame.unit_km};
}

std::optional<solver::Level> read_level(FieldReader& reader, const json& object, const std::string& pointer,
                                        bool required) {
    auto text = reader.string(object, pointer, "level", required);
    if (!text) return std::nullopt;
    auto level = solver::parse_level(*text);
    if (!level) reader.fail(pointer + "/level", "must be \"high\" or \"low\"");
    return level;
}

std::optional<solver::Point> read_point(FieldReader& reader, const json& value, const std::string& pointer,
                                        const CoordFrame& frame, bool allow_id) {
    const AxisNames names = axes(frame.crs);
    if (allow_id ? !reader.object(value, pointer, {"name", "level", names.x, names.y, "id"})
                 : !reader.object(value, pointer, {"name", "level", names.x, names.y}))
        return std::nullopt;
    auto name = reader.string(value, pointer, "name", true);
    auto level = read_level(reader, value, pointer, true);
    auto at = read_coord(reader, value, pointer, frame);
    if (!name || !level || !at) return std::nullopt;
    return solver::Point{*name, *level, *at};
}

std::optional<solver::UavLimits> read_uav(FieldReader& reader, const json& value, const std::string& pointer) {
    if (!reader.object(value, pointer, {"max_leg_km", "max_sortie_km", "speed_kmh"})) return std::nullopt;
    solver::UavLimits uav;
    auto positive = [&](const char* key) -> std::optional<double> {
        auto v = reader.number(value, pointer, key, false);
        if (v && !(*v > 0)) {
            reader.fail(pointer + "/" + key, "must be greater than 0");
            return std::nullopt;
        }
        return v;
    };
    uav.max_leg_km = positive("max_leg_km");
    uav.max_sortie_km = positive("max_sortie_km");
    uav.speed_kmh = positive("speed_kmh");
    return uav;
}

// "planar", "wgs84" or a projected CRS PROJ knows (planar km for the solver, the CRS
// name and its unit kept in forest.geo).
std::optional<Crs> read_crs(FieldReader& reader, const json& body, solver::GeoReference& geo) {
    if (!body.contains("crs")) return Crs::planar;
    auto text = reader.string(body, "", "crs", false);
    if (!text) return std::nullopt;
    if (auto crs = solver::parse_crs(*text)) return crs;
    try {
        const geo::ProjectedCrs projected = geo::find_projected_crs(*text);
        geo.projected = projected.name;
        geo.unit_km = projected.unit_km;
        return Crs::planar;
    } catch (const geo::CrsError& e) {
        reader.fail("/crs", "must be \"planar\", \"wgs84\" or a projected CRS PROJ knows such as \"EPSG:25832\": \"" +
                                *text + "\" " + e.what());
        return std::nullopt;
    }
}

// origin {lon, lat}: where x = y = 0 of a planar km grid lies (a local tangent plane).
void read_origin(FieldReader& reader, const json& body, std::optional<Crs> crs, solver::GeoReference& geo) {
    if (!body.contains("origin") || body["origin"].is_null()) return;
    if (crs != Crs::planar || !geo.projected.empty()) {
        reader.fail("/origin", "is only for \"planar\" forests (a wgs84 or projected forest already has its place)");
        return;
    }
    if (!reader.object(body["origin"], "/origin", {"lon", "lat"})) return;
    auto at = read_coord(reader, body["origin"], "/origin", CoordFrame(Crs::wgs84));
    if (!at) return;
    if (at->x < -180 || at->x > 180) reader.fail("/origin/lon", "must be between -180 and 180");
    else if (at->y < -89 || at->y > 89) reader.fail("/origin/lat", "must be between -89 and 89");
    else geo.origin = at;
}

// x, y of a document in its frame's units (the store keeps km).
json coordinates(const CoordFrame& frame, solver::Coord at) {
    const AxisNames names = axes(frame.crs);
    return {{names.x, at.x / frame.unit_km}, {names.y, at.y / frame.unit_km}};
}

void check_range(std::vector<FieldError>& errors, const std::string& pointer, Crs crs, solver::Coord at) {
    if (crs != Crs::wgs84) return;
    if (at.x < -180 || at.x > 180) errors.push_back({pointer + "/lon", "must be between -180 and 180"});
    if (at.y < -90 || at.y > 90) errors.push_back({pointer + "/lat", "must be between -90 and 90"});
}

}  // namespace

solver::Forest forest_from_json(const json& body, const InputLimits& limits) {
    std::vector<FieldError> errors;
    FieldReader reader(errors, limits.json);
    if (!reader.object(body, "",
                       {"name", "crs", "origin", "base", "rounds", "uav", "points", "id", "created_at", "updated_at"}))
        throw_if_any(std::move(errors), "Invalid forest");
    solver::Forest forest;
    const auto crs = read_crs(reader, body, forest.geo);
    forest.crs = crs.value_or(Crs::planar);
    read_origin(reader, body, crs, forest.geo);
    const CoordFrame frame = frame_of(forest);
    if (auto name = reader.string(body, "", "name", true)) forest.name = *name;
    if (auto rounds = reader.integer(body, "", "rounds", false, INT32_MIN, INT32_MAX))
        forest.rounds = static_cast<int>(*rounds);
    if (body.contains("uav"))
        if (auto uav = read_uav(reader, body["uav"], "/uav")) forest.uav = *uav;
    if (!body.contains("base")) {
        reader.fail("/base", "is required");
    } else if (crs && reader.object(body["base"], "/base", {axes(*crs).x, axes(*crs).y})) {
        if (auto at = read_coord(reader, body["base"], "/base", frame)) forest.bases.front().at = *at;
    }
    if (!body.contains("points")) {
        reader.fail("/points", "is required");
    } else if (!body["points"].is_array()) {
        reader.fail("/points", "must be an array");
    } else if (body["points"].size() > limits.max_points) {
        // Refuse before reading thousands of entries; too many points is a limit, not a typo.
        throw ValidationError(422, "Forest too large",
                              {{"/points", "has " + std::to_string(body["points"].size()) +
                                               " points; this server takes at most " +
                                               std::to_string(limits.max_points)}});
    } else if (crs) {
        const json& points = body["points"];
        for (std::size_t i = 0; i < points.size(); ++i)
            if (auto point = read_point(reader, points[i], "/points/" + std::to_string(i), frame, true))
                forest.points.push_back(std::move(*point));
    }
    throw_if_any(std::move(errors), "Invalid forest");
    check_plannable(forest, limits);
    return forest;
}

void check_plannable(const solver::Forest& forest, const InputLimits& limits) {
    std::vector<FieldError> errors;
    if (forest.rounds < 1 || forest.rounds > limits.max_rounds)
        errors.push_back({"/rounds", "must be between 1 and " + std::to_string(limits.max_rounds)});
    if (forest.points.size() > limits.max_points)
        errors.push_back({"/points", "has " + std::to_string(forest.points.size()) +
                                         " points; this server takes at most " + std::to_string(limits.max_points)});
    check_range(errors, "/base", forest.crs, forest.bases.front().at);
    for (std::size_t i = 0; i < forest.points.size(); ++i)
        check_range(errors, "/points/" + std::to_string(i), forest.crs, forest.points[i].at);
    if (errors.empty()) {
        try {
            solver::check_reachable(forest);
        } catch (const solver::InfeasibleInstance& e) {
            errors.push_back({e.field(), e.what()});
        }
    }
    if (!errors.empty()) throw ValidationError(422, "Forest cannot be planned", std::move(errors));
}

solver::Forest parse_forest(std::string_view text, const InputLimits& limits) {
    return forest_from_json(parse_json_body(text, limits.json), limits);
}

CoordFrame frame_of(const solver::Forest& forest) {
    return forest.geo.projected.empty() ? CoordFrame(forest.crs) : CoordFrame(forest.crs, forest.geo.unit_km);
}

json to_json(const solver::Point& point, const CoordFrame& frame) {
    json body = {{"name", point.name}, {"level", solver::to_string(point.level)}};
    body.update(coordinates(frame, point.at));
    return body;
}

json to_json(const solver::Forest& forest) {
    const CoordFrame frame = frame_of(forest);
    json body = {
        {"name", forest.name},
        {"crs", forest.geo.projected.empty() ? std::string(solver::to_string(forest.crs)) : forest.geo.projected},
        {"base", coordinates(frame, forest.bases.front().at)},
        {"rounds", forest.rounds},
    };
    if (forest.geo.origin) body["origin"] = {{"lon", forest.geo.origin->x}, {"lat", forest.geo.origin->y}};
    json uav = json::object();
    if (forest.uav.max_leg_km) uav["max_leg_km"] = *forest.uav.max_leg_km;
    if (forest.uav.max_sortie_km) uav["max_sortie_km"] = *forest.uav.max_sortie_km;
    if (forest.uav.speed_kmh) uav["speed_kmh"] = *forest.uav.speed_kmh;
    body["uav"] = uav;
    json points = json::array();
    for (const auto& point : forest.points) points.push_back(to_json(point, frame));
    body["points"] = std::move(points);
    return body;
}

solver::Point parse_point(std::string_view text, const CoordFrame& frame, const InputLimits& limits) {
    const json body = parse_json_body(text, limits.json);
    std::vector<FieldError> errors;
    FieldReader reader(errors, limits.json);
    auto point = read_point(reader, body, "", frame, false);
    throw_if_any(std::move(errors), "Invalid point");
    std::vector<FieldError> range;
    check_range(range, "", frame.crs, point->at);
    if (!range.empty()) throw ValidationError(422, "Point cannot be planned", std::move(range));
    return *point;
}

db::ForestPatch parse_forest_patch(std::string_view text, const InputLimits& limits) {
    const json body = parse_json_body(text, limits.json);
    std::vector<FieldError> errors;
    FieldReader reader(errors, limits.json);
    db::ForestPatch patch;
    if (reader.object(body, "", {"name", "rounds", "uav"})) {
        patch.name = reader.string(body, "", "name", false);
        if (auto rounds = reader.integer(body, "", "rounds", false, INT32_MIN, INT32_MAX))
            patch.rounds = static_cast<int>(*rounds);
        if (body.contains("uav")) patch.uav = read_uav(reader, body["uav"], "/uav");
        if (body.empty()) reader.fail("", "names no field to change (name, rounds, uav)");
    }
    throw_if_any(std::move(errors), "Invalid forest patch");
    if (patch.rounds && (*patch.rounds < 1 || *patch.rounds > limits.max_rounds))
        throw ValidationError(422, "Forest cannot be planned",
                              {{"/rounds", "must be between 1 and " + std::to_string(limits.max_rounds)}});
    return patch;
}

PointPatch parse_point_patch(std::string_view text, const CoordFrame& frame, const InputLimits& limits) {
    const json body = parse_json_body(text, limits.json);
    std::vector<FieldError> errors;
    FieldReader reader(errors, limits.json);
    PointPatch patch;
    const Crs crs = frame.crs;
    const AxisNames names = axes(crs);
    if (reader.object(body, "", {"name", "level", names.x, names.y})) {
        patch.name = reader.string(body, "", "name", false);
        patch.level = read_level(reader, body, "", false);
        patch.x = reader.number(body, "", names.x, false);
        patch.y = reader.number(body, "", names.y, false);
        if (body.empty()) reader.fail("", "names no field to change");
    }
    throw_if_any(std::move(errors), "Invalid point patch");
    if (patch.x) *patch.x *= frame.unit_km;
    if (patch.y) *patch.y *= frame.unit_km;
    std::vector<FieldError> range;
    if (crs == Crs::wgs84) {
        if (patch.x && (*patch.x < -180 || *patch.x > 180)) range.push_back({"/lon", "must be between -180 and 180"});
        if (patch.y && (*patch.y < -90 || *patch.y > 90)) range.push_back({"/lat", "must be between -90 and 90"});
    }
    if (!range.empty()) throw ValidationError(422, "Point cannot be planned", std::move(range));
    return patch;
}

}  // namespace lookout::api
