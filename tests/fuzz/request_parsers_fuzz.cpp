// libFuzzer target over every parser a request body reaches: forest documents, GeoJSON
// forests, points, patches and plan requests. A ValidationError is the expected answer
// to bad input; anything else escaping, a crash, a sanitizer report or a broken
// property below is a finding.
//
// Properties checked besides "no crash":
//  - the problem document of every ValidationError dumps with nlohmann's strict
//    (throwing) UTF-8 check: its details must never carry the client's invalid bytes;
//  - what was accepted renders and reads back the same (forest document, GeoJSON
//    forest, plan request).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/forest_json.h"
#include "api/geojson.h"
#include "api/plan_json.h"
#include "api/problem.h"

namespace {

template <typename Parse>
void expect_clean(Parse&& parse) {
    try {
        parse();
    } catch (const lookout::api::ValidationError& error) {
        (void)lookout::api::to_json(lookout::api::to_problem(error)).dump();  // throws on invalid UTF-8
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lookout;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    expect_clean([&] {
        const solver::Forest forest = api::parse_forest(text);
        if (api::parse_forest(api::to_json(forest).dump()) != forest) __builtin_trap();
    });
    expect_clean([&] {
        const solver::Forest forest = api::parse_forest_geojson(text);
        if (api::parse_forest_geojson(api::forest_to_geojson(forest).dump()) != forest) __builtin_trap();
    });
    expect_clean([&] {
        const api::PlanRequest request = api::parse_plan_request(text);
        if (api::parse_plan_request(api::to_json(request).dump()) != request) __builtin_trap();
    });
    expect_clean([&] { (void)api::parse_point(text, solver::Crs::wgs84); });
    expect_clean([&] { (void)api::parse_point(text, solver::Crs::planar); });
    expect_clean([&] { (void)api::parse_forest_patch(text); });
    expect_clean([&] { (void)api::parse_point_patch(text, solver::Crs::planar); });
    return 0;
}
