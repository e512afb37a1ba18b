// The fleet forest's GeoJSON through GDAL (ogr2ogr, gdal-bin is a test package) and back:
// GDAL gives every feature every attribute (null where unset), stores integers as it
// likes and keeps Points and Polygons in one layer; the forest must still read back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "api/geojson.h"
#include "tests/api/view_fixtures.h"

namespace lookout::api {
namespace {

void expect_same_within_1mm(const solver::Forest& got, const solver::Forest& sent, const std::string& how) {
    const auto near = [](solver::Coord a, solver::Coord b) { return std::hypot(a.x - b.x, a.y - b.y) < 1e-8; };
    ASSERT_EQ(got.bases.size(), sent.bases.size()) << how;
    ASSERT_EQ(got.no_fly.size(), sent.no_fly.size()) << how;
    ASSERT_EQ(got.points.size(), sent.points.size()) << how;
    solver::Forest moved = got;
    for (std::size_t b = 0; b < sent.bases.size(); ++b) {
        EXPECT_TRUE(near(got.bases[b].at, sent.bases[b].at)) << how << ": base " << sent.bases[b].name;
        moved.bases[b].at = sent.bases[b].at;
    }
    for (std::size_t z = 0; z < sent.no_fly.size(); ++z) {
        ASSERT_EQ(got.no_fly[z].ring.size(), sent.no_fly[z].ring.size()) << how;
        for (std::size_t c = 0; c < sent.no_fly[z].ring.size(); ++c) {
            EXPECT_TRUE(near(got.no_fly[z].ring[c], sent.no_fly[z].ring[c])) << how << ": corner " << c;
            moved.no_fly[z].ring[c] = sent.no_fly[z].ring[c];
        }
    }
    for (std::size_t i = 0; i < sent.points.size(); ++i) {
        EXPECT_TRUE(near(got.points[i].at, sent.points[i].at)) << how << ": " << sent.points[i].name;
        moved.points[i].at = sent.points[i].at;
    }
    EXPECT_EQ(moved, sent) << how;  // names, UAVs, settings, levels
}

int run(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

TEST(GeoJsonGdal, FleetForestReadsBackThroughGeoPackageAndGeoJson) {
    ASSERT_EQ(run("ogr2ogr --version"), 0) << "ogr2ogr (gdal-bin) is a test package (scripts/debian-packages.txt)";
    const solver::Forest forest = testing::fleet_forest();
    testing::TempDir dir;
    std::ofstream(dir.file("forest.geojson")) << forest_to_geojson(forest).dump();
    ASSERT_EQ(run("ogr2ogr -f GPKG " + dir.file("forest.gpkg") + " " + dir.file("forest.geojson")), 0);
    ASSERT_EQ(run("ogr2ogr -f GeoJSON " + dir.file("from-gpkg.geojson") + " " + dir.file("forest.gpkg")), 0);
    ASSERT_EQ(run("ogr2ogr -f GeoJSON " + dir.file("copy.geojson") + " " + dir.file("forest.geojson")), 0);
    for (const char* file : {"from-gpkg.geojson", "copy.geojson"}) {
        const std::string text = testing::read_file_text(dir.file(file));
        ASSERT_FALSE(text.empty()) << file;
        expect_same_within_1mm(parse_forest_geojson(text), forest, file);
    }
}

}  // namespace
}  // namespace lookout::api
