#include "api/ogc.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "api/flights.h"
#include "api/problem.h"
#include "geo/crs.h"

namespace lookout::api {
namespace {

using nlohmann::json;

constexpr const char* kGeoJson = "application/geo+json";

json link(const std::string& href, const char* rel, const char* type, const char* title = nullptr) {
    json out = {{"href", href}, {"rel", rel}, {"type", type}};
    if (title) out["title"] = title;
    return out;
}

const char* title_of(std::string_view collection) {
    if (collection == "forests") return "Forests (their base stations)";
    if (collection == "points") return "Inspection points";
    if (collection == "plans") return "Finished patrol plans (all sorties)";
    return "Sorties of finished plans";
}

std::optional<solver::Forest> placed(const solver::Forest& forest) {
    if (!geo::has_place_on_earth(forest)) return std::nullopt;
    try {
        return geo::wgs84_view(forest);
    } catch (const geo::CrsError&) {
        return std::nullopt;
    }
}

json point_geometry(solver::Coord at) { return {{"type", "Point"}, {"coordinates", {at.x, at.y}}}; }

json sortie_line(const Flight& flight) {
    json line = json::array();
    for (const FlightVertex& vertex : flight) line.push_back({vertex.at.x, vertex.at.y});
    return line;
}

// The sorties' flown polylines in lon/lat, [round][sortie]; empty without a place on Earth.
std::vector<std::vector<Flight>> placed_flights(const solver::Forest& forest, const solver::Plan& plan) {
    if (!geo::has_place_on_earth(forest)) return {};
    try {
        return lonlat_flights(forest, plan);
    } catch (const geo::CrsError&) {
        return {};
    }
}

json feature(std::int64_t id, json geometry, json properties) {
    return {{"type", "Feature"}, {"id", id}, {"geometry", std::move(geometry)}, {"properties", std::move(properties)}};
}

// A whole number in [min, max] or a 400 naming the parameter.
std::int64_t integer_parameter(const std::string& text, const char* name, std::int64_t min, std::int64_t max) {
    char* end = nullptr;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || value < min || value > max)
        throw ValidationError(400, "Invalid query parameter",
                              {{std::string("/") + name, "must be a whole number from " + std::to_string(min) +
                                                             " to " + std::to_string(max)}});
    return value;
}

// The URI when `offered` lists it, CRS84 when absent, else a 400 naming the parameter.
std::string offered_crs(const std::optional<std::string>& uri, const char* name, const OgcCrsList& offered) {
    if (!uri) return geo::kCrs84Uri;
    if (std::find(offered.uris.begin(), offered.uris.end(), *uri) == offered.uris.end())
        throw ValidationError(400, "Invalid query parameter",
                              {{std::string("/") + name, "must be one of the collection's crs list (see "
                                                         "/ogc/collections/{collectionId}), not '" + *uri + "'"}});
    return *uri;
}

// A box in another CRS as the CRS84 envelope of its edges (sampled: straight edges of a
// projected box bend in lon/lat).
std::array<double, 4> crs84_envelope(const std::array<double, 4>& box, const std::string& uri) {
    const geo::UriTransform transform(uri);
    std::array<double, 4> out{INFINITY, INFINITY, -INFINITY, -INFINITY};
    constexpr int kSteps = 8;
    try {
        for (int i = 0; i <= kSteps; ++i) {
            const double t = static_cast<double>(i) / kSteps;
            const double x = box[0] + t * (box[2] - box[0]), y = box[1] + t * (box[3] - box[1]);
            for (const solver::Coord at : {solver::Coord{x, box[1]}, solver::Coord{x, box[3]},
                                           solver::Coord{box[0], y}, solver::Coord{box[2], y}}) {
                const solver::Coord lonlat = transform.to_crs84(at);
                out = {std::min(out[0], lonlat.x), std::min(out[1], lonlat.y), std::max(out[2], lonlat.x),
                       std::max(out[3], lonlat.y)};
            }
        }
    } catch (const geo::CrsError& error) {
        throw ValidationError(400, "Invalid query parameter", {{"/bbox", std::string("in bbox-crs: ") + error.what()}});
    }
    return out;
}

}  // namespace

void ogc_reproject(json& features, const std::string& crs_uri) {
    if (crs_uri == geo::kCrs84Uri) return;
    const geo::UriTransform transform(crs_uri);
    const auto move = [&](json& position) {
        const solver::Coord at = transform.from_crs84({position[0].get<double>(), position[1].get<double>()});
        position = {at.x, at.y};
    };
    for (json& feature : features) {
        json& geometry = feature["geometry"];
        if (geometry.is_null()) continue;
        json& coordinates = geometry["coordinates"];
        try {
            if (geometry["type"] == "Point") move(coordinates);
            else if (geometry["type"] == "LineString") for (json& p : coordinates) move(p);
            else for (json& line : coordinates) for (json& p : line) move(p);
        } catch (const geo::CrsError& error) {
            throw ValidationError(400, "Invalid query parameter",
                                  {{"/crs", "feature " + feature["id"].dump() + ": " + error.what()}});
        }
    }
}

bool is_ogc_collection(std::string_view name) {
    return std::find(std::begin(kOgcCollections), std::end(kOgcCollections), name) != std::end(kOgcCollections);
}

json ogc_landing_page(const std::string& base, const std::string& service_desc) {
    return {{"title", "Lookout"},
            {"description", "Forest-fire UAV patrols: forests, inspection points, plans and sorties (read-only)"},
            {"links", json::array({link(base, "self", "application/json", "This document"),
                                   link(service_desc, "service-desc", "application/vnd.oai.openapi;version=3.1",
                                        "The API definition (the whole service's openapi.yaml)"),
                                   link(base + "/conformance", "conformance", "application/json"),
                                   link(base + "/collections", "data", "application/json")})}};
}

json ogc_conformance() {
    return {{"conformsTo", json::array({"http://www.opengis.net/spec/ogcapi-features-1/1.0/conf/core",
                                        "http://www.opengis.net/spec/ogcapi-features-1/1.0/conf/geojson",
                                        "http://www.opengis.net/spec/ogcapi-features-2/1.0/conf/crs"})}};
}

OgcCrsList ogc_crs_list(const std::vector<std::string>& forest_projected_crs) {
    OgcCrsList list{{geo::kCrs84Uri, geo::ogc_crs_uri("EPSG:4326")}, geo::kCrs84Uri};
    bool shared = !forest_projected_crs.empty();
    for (const std::string& name : forest_projected_crs) {
        const std::string uri = geo::ogc_crs_uri(name);
        shared = shared && !uri.empty() && name == forest_projected_crs.front();
        if (!uri.empty() && std::find(list.uris.begin(), list.uris.end(), uri) == list.uris.end())
            list.uris.push_back(uri);
    }
    if (shared) list.storage = geo::ogc_crs_uri(forest_projected_crs.front());
    return list;
}

json ogc_collection(const std::string& base, std::string_view collection, const OgcCrsList& crs) {
    const std::string self = base + "/collections/" + std::string(collection);
    return {{"id", collection},
            {"title", title_of(collection)},
            {"itemType", "feature"},
            {"crs", crs.uris},
            {"storageCrs", crs.storage},
            {"links", json::array({link(self, "self", "application/json"),
                                   link(self + "/items", "items", kGeoJson, "The features")})}};
}

json ogc_collections(const std::string& base, const OgcCrsList& crs) {
    json collections = json::array();
    for (const char* name : kOgcCollections) collections.push_back(ogc_collection(base, name, crs));
    return {{"links", json::array({link(base + "/collections", "self", "application/json")})},
            {"collections", std::move(collections)}};
}

OgcQuery parse_ogc_query(const OgcParameters& parameters, const OgcCrsList& offered) {
    const auto& [limit, offset, bbox, crs, bbox_crs] = parameters;
    OgcQuery query;
    query.crs = offered_crs(crs, "crs", offered);
    const std::string box_crs = offered_crs(bbox_crs, "bbox-crs", offered);
    if (bbox_crs) query.bbox_crs = *bbox_crs;
    if (limit) query.limit = static_cast<int>(integer_parameter(*limit, "limit", 1, 10000));
    if (offset) query.offset = integer_parameter(*offset, "offset", 0, std::numeric_limits<std::int32_t>::max());
    if (bbox) {
        std::array<double, 4> box{};
        const char* at = bbox->c_str();
        bool ok = true;
        for (std::size_t i = 0; i < 4 && ok; ++i) {
            char* end = nullptr;
            box[i] = std::strtod(at, &end);
            ok = end != at && std::isfinite(box[i]) && (i == 3 ? *end == '\0' : *end == ',');
            at = end + 1;
        }
        if (!ok || box[0] > box[2] || box[1] > box[3])
            throw ValidationError(400, "Invalid query parameter",
                                  {{"/bbox", "must be four numbers min,min,max,max in bbox-crs's axis order "
                                             "(CRS84: minlon,minlat,maxlon,maxlat; min <= max)"}});
        query.bbox = box_crs == geo::kCrs84Uri ? box : crs84_envelope(box, box_crs);
    }
    return query;
}

json ogc_forest_feature(std::int64_t id, const solver::Forest& forest) {
    const auto lonlat = placed(forest);
    json properties = {{"name", forest.name},
                       {"crs", forest.geo.projected.empty() ? std::string(solver::to_string(forest.crs))
                                                            : forest.geo.projected},
                       {"rounds", forest.rounds},
                       {"points", forest.points.size()}};
    // The geometry stays one Point (the first base) so that the collection keeps one
    // geometry type for GIS tools; a fleet's bases and zones are counted beside it.
    if (solver::has_fleet_fields(forest)) {
        std::string names;
        for (const auto& base : forest.bases) names += (names.empty() ? "" : ", ") + base.name;
        properties["bases"] = names;
        properties["uavs"] = uav_count(forest);
        properties["zones"] = forest.no_fly.size();
    }
    return feature(id, lonlat ? point_geometry(lonlat->bases.front().at) : json(nullptr), std::move(properties));
}

std::vector<json> ogc_point_features(std::int64_t forest_id, const std::vector<std::int64_t>& point_ids,
                                     const solver::Forest& forest) {
    const auto lonlat = placed(forest);
    std::vector<json> out;
    for (std::size_t i = 0; i < forest.points.size() && i < point_ids.size(); ++i)
        out.push_back(feature(point_ids[i], lonlat ? point_geometry(lonlat->points[i].at) : json(nullptr),
                              {{"forest_id", forest_id},
                               {"name", forest.points[i].name},
                               {"level", solver::to_string(forest.points[i].level)}}));
    return out;
}

json ogc_plan_feature(std::int64_t plan_id, std::int64_t forest_id, const solver::Forest& forest,
                      const solver::Plan& plan) {
    const auto flights = placed_flights(forest, plan);
    json lines = json::array();
    std::size_t sorties = 0;
    for (std::size_t r = 0; r < plan.rounds.size(); ++r)
        for (std::size_t s = 0; s < plan.rounds[r].sorties.size(); ++s) {
            ++sorties;
            if (!flights.empty()) lines.push_back(sortie_line(flights[r][s]));
        }
    json geometry = !flights.empty() ? json{{"type", "MultiLineString"}, {"coordinates", std::move(lines)}} : json(nullptr);
    return feature(plan_id, std::move(geometry),
                   {{"forest_id", forest_id}, {"forest", forest.name}, {"total_km", plan.total_km},
                    {"rounds", plan.rounds.size()}, {"sorties", sorties}});
}

std::vector<json> ogc_sortie_features(std::int64_t plan_id, const solver::Forest& forest, const solver::Plan& plan) {
    const auto flights = placed_flights(forest, plan);
    std::vector<json> out;
    for (std::size_t r = 0; r < plan.rounds.size(); ++r)
        for (std::size_t s = 0; s < plan.rounds[r].sorties.size(); ++s) {
            const auto& sortie = plan.rounds[r].sorties[s];
            const std::int64_t id = plan_id * 1000000 + static_cast<std::int64_t>((r + 1) * 1000 + s + 1);
            json geometry = !flights.empty() ? json{{"type", "LineString"}, {"coordinates", sortie_line(flights[r][s])}}
                                             : json(nullptr);
            out.push_back(feature(id, std::move(geometry),
                                  {{"plan_id", plan_id}, {"round", r + 1}, {"sortie", s + 1},
                                   {"base", base_of(forest, sortie).name}, {"uav", sortie.uav}, {"km", sortie.km},
                                   {"stops", sortie.stops.size()}}));
        }
    return out;
}

bool ogc_in_bbox(const json& feature, const std::array<double, 4>& bbox) {
    const json& geometry = feature["geometry"];
    if (geometry.is_null()) return false;
    double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
    const auto visit = [&](const json& position) {
        min_x = std::min(min_x, position[0].get<double>());
        max_x = std::max(max_x, position[0].get<double>());
        min_y = std::min(min_y, position[1].get<double>());
        max_y = std::max(max_y, position[1].get<double>());
    };
    const json& coordinates = geometry["coordinates"];
    if (geometry["type"] == "Point") visit(coordinates);
    else if (geometry["type"] == "LineString") for (const json& p : coordinates) visit(p);
    else for (const json& line : coordinates) for (const json& p : line) visit(p);
    return min_x <= bbox[2] && max_x >= bbox[0] && min_y <= bbox[3] && max_y >= bbox[1];
}

json ogc_items_page(const std::string& base, std::string_view collection, std::vector<json> features,
                    const OgcQuery& query, const std::string& bbox_text) {
    const std::int64_t matched = static_cast<std::int64_t>(features.size());
    const std::int64_t first = std::min(query.offset, matched);
    const std::int64_t last = std::min(first + query.limit, matched);
    json page = json::array();
    for (std::int64_t i = first; i < last; ++i) page.push_back(std::move(features[static_cast<std::size_t>(i)]));
    const std::string items = base + "/collections/" + std::string(collection) + "/items";
    const auto url = [&](std::int64_t offset) {
        std::string href = items + "?limit=" + std::to_string(query.limit) + "&offset=" + std::to_string(offset);
        if (!bbox_text.empty()) href += "&bbox=" + bbox_text;
        if (!query.bbox_crs.empty()) href += "&bbox-crs=" + query.bbox_crs;
        if (query.crs != geo::kCrs84Uri) href += "&crs=" + query.crs;
        return href;
    };
    json links = json::array({link(url(first), "self", kGeoJson)});
    if (last < matched) links.push_back(link(url(last), "next", kGeoJson, "Next page"));
    if (first > 0) links.push_back(link(url(std::max<std::int64_t>(0, first - query.limit)), "prev", kGeoJson));
    return {{"type", "FeatureCollection"},
            {"numberMatched", matched},
            {"numberReturned", last - first},
            {"links", std::move(links)},
            {"features", std::move(page)}};
}

}  // namespace lookout::api
