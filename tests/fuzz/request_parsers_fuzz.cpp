// libFuzzer target over every parser a request body reaches: forest documents, GeoJSON
// forests, points, patches and plan requests. A ValidationError is the expected answer
// to bad input; anything else escaping, a crash or a sanitizer report is a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/forest_json.h"
#include "api/geojson.h"
#include "api/plan_json.h"

namespace {

template <typename Parse>
void expect_clean(Parse&& parse) {
    try {
        parse();
    } catch (const lookout::api::ValidationError&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lookout;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    expect_clean([&] {
        const solver::Forest forest = api::parse_forest(text);
        // What we accepted must render and read back the same.
        if (api::parse_forest(api::to_json(forest).dump()) != forest) __builtin_trap();
    });
    expect_clean([&] { (void)api::parse_forest_geojson(text); });
    expect_clean([&] { (void)api::parse_plan_request(text); });
    expect_clean([&] { (void)api::parse_point(text, solver::Crs::wgs84); });
    expect_clean([&] { (void)api::parse_forest_patch(text); });
    expect_clean([&] { (void)api::parse_point_patch(text, solver::Crs::planar); });
    return 0;
}
