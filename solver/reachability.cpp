#include "solver/reachability.h"

#include <cmath>
#include <sstream>
#include <string>
#include <unordered_set>

#include "solver/geometry.h"

namespace lookout::solver {
namespace {

std::string describe(double km) {
    std::ostringstream out;
    out.precision(6);
    out << km;
    return out.str();
}

bool valid_coord(Crs crs, Coord c) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) return false;
    if (crs == Crs::wgs84) return c.x >= -180 && c.x <= 180 && c.y >= -90 && c.y <= 90;
    return true;
}

void check_limit(const char* field, const std::optional<double>& value) {
    if (value && !(std::isfinite(*value) && *value > 0))
        throw InfeasibleInstance(std::string("uav.") + field + " must be a positive number",
                                 std::string("/uav/") + field);
}

void check_point_fields(const Forest& forest, const Point& point, std::size_t index, const std::string& field) {
    if (point.name.empty())
        throw InfeasibleInstance("point " + std::to_string(index + 1) + " has no name", field + "/name");
    if (!valid_coord(forest.crs, point.at))
        throw InfeasibleInstance("point '" + point.name + "' has an invalid coordinate", field);
}

// base -> point -> base within both limits: the shortest sortie that visits the point.
void check_point_reach(const Forest& forest, const Point& point, const std::string& field) {
    const double out_km = distance_km(forest.crs, forest.bases.front().at, point.at);
    if (!leg_within(forest.uav, out_km))
        throw InfeasibleInstance("point '" + point.name + "' is " + describe(out_km) +
                                     " km from the base, beyond uav.max_leg_km " + describe(*forest.uav.max_leg_km),
                                 field);
    if (forest.uav.max_sortie_km && 2 * out_km > *forest.uav.max_sortie_km + kLimitSlackKm)
        throw InfeasibleInstance("point '" + point.name + "' needs a sortie of " + describe(2 * out_km) +
                                     " km, beyond uav.max_sortie_km " + describe(*forest.uav.max_sortie_km),
                                 field);
}

// The field of base b: "/base" for a document's single base, "/bases/<b>" otherwise.
std::string base_field(const Forest& forest, std::size_t b) {
    if (forest.bases.size() == 1 && forest.bases.front().name == kSingleBaseName) return "/base";
    return "/bases/" + std::to_string(b);
}

void check_bases(const Forest& forest) {
    if (forest.bases.empty()) throw InfeasibleInstance("the forest needs a base", "/bases");
    std::unordered_set<std::string_view> seen;
    for (std::size_t b = 0; b < forest.bases.size(); ++b) {
        const Base& base = forest.bases[b];
        const std::string field = base_field(forest, b);
        if (base.name.empty()) throw InfeasibleInstance("base " + std::to_string(b + 1) + " has no name", field + "/name");
        if (!seen.insert(base.name).second)
            throw InfeasibleInstance("base name '" + base.name + "' is used twice", field + "/name");
        if (!valid_coord(forest.crs, base.at))
            throw InfeasibleInstance(b == 0 && field == "/base" ? std::string("base has an invalid coordinate")
                                                                : "base '" + base.name + "' has an invalid coordinate",
                                     field);
        if (base.uavs < 1)
            throw InfeasibleInstance("base '" + base.name + "' needs at least 1 UAV", field + "/uavs");
    }
}

}  // namespace

bool leg_within(const UavLimits& uav, double leg_km) {
    return !uav.max_leg_km || leg_km <= *uav.max_leg_km + kLimitSlackKm;
}

void check_settings(const Forest& forest) {
    if (forest.rounds < 1) throw InfeasibleInstance("rounds must be at least 1", "/rounds");
    check_limit("max_leg_km", forest.uav.max_leg_km);
    check_limit("max_sortie_km", forest.uav.max_sortie_km);
    check_limit("speed_kmh", forest.uav.speed_kmh);
    if (forest.uav.turnaround_min && !(std::isfinite(*forest.uav.turnaround_min) && *forest.uav.turnaround_min >= 0))
        throw InfeasibleInstance("uav.turnaround_min must be a number of minutes, 0 or more", "/uav/turnaround_min");
    if (forest.round_minutes) {
        if (!(std::isfinite(*forest.round_minutes) && *forest.round_minutes > 0))
            throw InfeasibleInstance("round_minutes must be a positive number", "/round_minutes");
        if (!forest.uav.speed_kmh)
            throw InfeasibleInstance("round_minutes needs uav.speed_kmh to turn km into minutes", "/round_minutes");
    }
    check_bases(forest);
}

void check_point(const Forest& forest, const Point& point, std::size_t index) {
    const std::string field = "/points/" + std::to_string(index);
    check_point_fields(forest, point, index, field);
    check_point_reach(forest, point, field);
}

void check_reachable(const Forest& forest) {
    check_settings(forest);
    // Names and coordinates of every point first, then reachability: the order in which
    // the first error is reported stays the one clients have always seen.
    std::unordered_set<std::string_view> seen;
    seen.reserve(forest.points.size());
    for (std::size_t i = 0; i < forest.points.size(); ++i) {
        const Point& point = forest.points[i];
        const std::string field = "/points/" + std::to_string(i);
        if (point.name.empty())
            throw InfeasibleInstance("point " + std::to_string(i + 1) + " has no name", field + "/name");
        if (!seen.insert(point.name).second)
            throw InfeasibleInstance("point name '" + point.name + "' is used twice", field + "/name");
        check_point_fields(forest, point, i, field);
    }
    for (std::size_t i = 0; i < forest.points.size(); ++i)
        check_point_reach(forest, forest.points[i], "/points/" + std::to_string(i));
}

}  // namespace lookout::solver
