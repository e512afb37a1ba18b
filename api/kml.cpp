#include "api/kml.h"

#include <array>
#include <cstdio>
#include <sstream>

#include "api/svg.h"

namespace lookout::api {
namespace {

// route.svg's round colours as KML aabbggrr.
constexpr std::array<const char*, 8> kRoundColours = {"ffb4771f", "ff2827d6", "ff2ca02c", "ff0e7fff",
                                                      "ffbd6794", "ff4b568c", "ffc277e3", "ffcfbe17"};

std::string number(double value, const char* format) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}
std::string tuple(solver::Coord at, double alt_m) {
    std::string out = number(at.x, "%.8f");
    out += ',';
    out += number(at.y, "%.8f");
    out += ',';
    out += number(alt_m, "%.1f");
    return out;
}

// <ExtendedData> with one <Data> per field, so that GIS tools read them as attributes.
std::string extended_data(std::initializer_list<std::pair<const char*, std::string>> fields) {
    std::string out = "<ExtendedData>";
    for (const auto& [name, value] : fields)
        out += std::string("<Data name=\"") + name + "\"><value>" + xml_escape(value) + "</value></Data>";
    return out + "</ExtendedData>";
}

}  // namespace

std::string route_kml(const solver::Forest& input, const solver::Plan& plan, const MissionOptions& options) {
    const solver::Forest forest = mission_forest(input, "KML");
    const auto point_of = [&](int node) -> const solver::Point& {
        return forest.points[static_cast<std::size_t>(node - 1)];
    };
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>" << xml_escape(forest.name)
        << "</name>\n<description>" << xml_escape("Patrol plan: " + number(plan.total_km, "%.2f") + " km over " +
                                                  std::to_string(plan.rounds.size()) + " rounds")
        << "</description>\n";
    for (std::size_t r = 0; r < plan.rounds.size(); ++r)
        out << "<Style id=\"round-" << r + 1 << "\"><LineStyle><color>" << kRoundColours[r % kRoundColours.size()]
            << "</color><width>3</width></LineStyle></Style>\n";
    // High points (every round) red and larger, low points (once a day) yellow, the base white.
    out << "<Style id=\"point-high\"><IconStyle><color>ff0000ff</color><scale>1.2</scale><Icon><href>"
           "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png</href></Icon></IconStyle></Style>\n"
        << "<Style id=\"point-low\"><IconStyle><color>ff00ffff</color><scale>0.8</scale><Icon><href>"
           "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png</href></Icon></IconStyle></Style>\n"
        << "<Style id=\"base\"><IconStyle><color>ffffffff</color><scale>1.4</scale><Icon><href>"
           "http://maps.google.com/mapfiles/kml/shapes/heliport.png</href></Icon></IconStyle></Style>\n";
    out << "<Placemark><name>Base station</name><styleUrl>#base</styleUrl>" << extended_data({{"role", "base"}})
        << "<Point><coordinates>" << tuple(forest.bases.front().at, 0)
        << "</coordinates></Point></Placemark>\n";
    for (std::size_t r = 0; r < plan.rounds.size(); ++r) {
        const auto& round = plan.rounds[r];
        out << "<Folder><name>Round " << r + 1 << "</name><description>" << number(round.km, "%.2f") << " km in "
            << round.sorties.size() << (round.sorties.size() == 1 ? " sortie" : " sorties") << "</description>\n";
        for (std::size_t s = 0; s < round.sorties.size(); ++s) {
            const auto& sortie = round.sorties[s];
            std::string stops;
            for (int node : sortie.stops) stops += (stops.empty() ? "" : ", ") + point_of(node).name;
            out << "<Placemark><name>Round " << r + 1 << ", sortie " << s + 1 << "</name><description>"
                << xml_escape(number(sortie.km, "%.2f") + " km: base, " + stops + ", base") << "</description><styleUrl>#round-"
                << r + 1 << "</styleUrl>"
                << extended_data({{"round", std::to_string(r + 1)},
                                  {"sortie", std::to_string(s + 1)},
                                  {"km", number(sortie.km, "%.3f")},
                                  {"stops", std::to_string(sortie.stops.size())}})
                << "<LineString><tessellate>1</tessellate><altitudeMode>relativeToGround</altitudeMode>"
                << "<coordinates>" << tuple(forest.bases.front().at, 0);
            for (int node : sortie.stops) out << ' ' << tuple(point_of(node).at, options.alt_m);
            out << ' ' << tuple(forest.bases.front().at, 0) << "</coordinates></LineString></Placemark>\n";
        }
        out << "</Folder>\n";
    }
    out << "<Folder><name>Inspection points</name>\n";
    for (const auto& point : forest.points)
        out << "<Placemark><name>" << xml_escape(point.name) << "</name><description>"
            << (point.level == solver::Level::high ? "high level: every round" : "low level: once a day")
            << "</description><styleUrl>#point-" << solver::to_string(point.level) << "</styleUrl>"
            << extended_data({{"role", "point"}, {"level", std::string(solver::to_string(point.level))}}) << "<Point><coordinates>" << tuple(point.at, 0) << "</coordinates></Point></Placemark>\n";
    out << "</Folder>\n</Document>\n</kml>\n";
    return out.str();
}

}  // namespace lookout::api
