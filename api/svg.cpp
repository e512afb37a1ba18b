#include "api/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "solver/geometry.h"
#include "solver/plan.h"

namespace lookout::api {
namespace {

using solver::Coord;

constexpr double kWidthPx = 800;
constexpr double kMarginPx = 16;
constexpr double kLegendRowPx = 22;
// Tableau 10: distinct on white and for the common colour-vision deficiencies.
constexpr std::array<const char*, 8> kRoundColours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
// Sorties after the first of a round are dashed so that they stay apart in one colour.
constexpr std::array<const char*, 4> kSortieDashes = {"10 4", "3 3", "12 4 3 4", "6 2"};
// Above this many points the names stay in the <title>s only; labels would overlap.
constexpr std::size_t kMaxLabelledPoints = 80;

std::string fixed(double value, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}
std::string px(double value) { return fixed(value, 1); }
// Enough digits that a client inverting the projection lands within centimetres.
std::string precise(double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10g", value);
    return buffer;
}
// Path commands. Appending instead of "M" + std::string sidesteps GCC 12's false
// -Wrestrict warning on operator+(const char*, std::string&&).
std::string path_command(char command, double u, double v) {
    std::string out(1, command);
    out += px(u);
    out += ' ';
    out += px(v);
    return out;
}
std::string move_to(double u, double v) { return path_command('M', u, v); }
std::string line_to(double u, double v) { return path_command('L', u, v); }
std::string km_text(double km) { return fixed(km, 2) + " km"; }

const char* round_colour(std::size_t round) { return kRoundColours[round % kRoundColours.size()]; }

// Forest coordinates -> km in a local frame -> viewBox pixels. For wgs84, a local
// equirectangular projection about the centre of the forest (north up); planar
// coordinates are km already.
class Projection {
  public:
    Projection(const solver::Forest& forest, double max_height_px) {
        std::vector<Coord> all{forest.bases.front().at};
        for (const auto& p : forest.points) all.push_back(p.at);
        double lo_x = all[0].x, hi_x = lo_x, lo_y = all[0].y, hi_y = lo_y;
        for (const Coord& c : all) {
            lo_x = std::min(lo_x, c.x), hi_x = std::max(hi_x, c.x);
            lo_y = std::min(lo_y, c.y), hi_y = std::max(hi_y, c.y);
        }
        if (forest.crs == solver::Crs::wgs84) {
            lon0_ = (lo_x + hi_x) / 2;
            lat0_ = (lo_y + hi_y) / 2;
            ky_ = solver::kEarthRadiusKm * std::numbers::pi / 180;
            kx_ = ky_ * std::cos(lat0_ * std::numbers::pi / 180);
        }
        min_x_ = to_km_x(lo_x), max_x_ = to_km_x(hi_x);
        min_y_ = to_km_y(lo_y), max_y_ = to_km_y(hi_y);
        // A little room around the outermost marks; at least 1 km across.
        const double span = std::max({max_x_ - min_x_, max_y_ - min_y_, 1.0});
        const double pad = span * 0.06;
        min_x_ -= pad, max_x_ += pad, min_y_ -= pad, max_y_ += pad;
        const double width = std::max(max_x_ - min_x_, span * 0.25), height = std::max(max_y_ - min_y_, span * 0.25);
        const double map_w = kWidthPx - 2 * kMarginPx;
        map_h_ = std::clamp(map_w * height / width, 240.0, max_height_px);
        scale_ = std::min(map_w / width, map_h_ / height);
        left_ = kMarginPx + (map_w - (max_x_ - min_x_) * scale_) / 2 - 0;
        top_ = kMarginPx + (map_h_ - (max_y_ - min_y_) * scale_) / 2;
    }

    double u(Coord c) const { return left_ + (to_km_x(c.x) - min_x_) * scale_; }
    double v(Coord c) const { return top_ + (max_y_ - to_km_y(c.y)) * scale_; }
    double px_per_km() const { return scale_; }
    double map_bottom() const { return kMarginPx + map_h_; }

    // u = (x - x0) * sx and v = (y0 - y) * sy in forest coordinates.
    std::string data_attributes(solver::Crs crs) const {
        const double x0 = lon0_ + (min_x_ - left_ / scale_) / kx_;
        const double y0 = lat0_ + (max_y_ + top_ / scale_) / ky_;
        return std::string(" data-crs=\"") + std::string(solver::to_string(crs)) + "\" data-x0=\"" + precise(x0) +
               "\" data-y0=\"" + precise(y0) + "\" data-sx=\"" + precise(kx_ * scale_) + "\" data-sy=\"" +
               precise(ky_ * scale_) + "\"";
    }

  private:
    double to_km_x(double x) const { return (x - lon0_) * kx_; }
    double to_km_y(double y) const { return (y - lat0_) * ky_; }

    double lon0_ = 0, lat0_ = 0, kx_ = 1, ky_ = 1;
    double min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
    double scale_ = 1, left_ = 0, top_ = 0, map_h_ = 0;
};

// 1, 2 or 5 times a power of ten, the largest not above `limit`.
double nice_floor(double limit) {
    const double power = std::pow(10.0, std::floor(std::log10(limit)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * power <= limit) return m * power;
    return power;
}
// 1, 2 or 5 times a power of ten, the smallest not below `target`.
double nice_ceil(double target) {
    const double power = std::pow(10.0, std::floor(std::log10(target)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * power >= target * (1 - 1e-9)) return m * power;
    return 10 * power;
}

const char* kStyle =
    "<style>"
    "text{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;fill:#222}"
    ".label{font-size:10px;fill:#444;paint-order:stroke;stroke:#fff;stroke-width:3px}"
    ".legend{font-size:13px}"
    ".sortie{fill:none;stroke-width:2;stroke-linejoin:round;opacity:.85}"
    ".sortie-group:hover .sortie{stroke-width:4;opacity:1}"
    ".high path{fill:#222;stroke:#fff;stroke-width:1}"
    ".low circle{fill:#fff;stroke:#222;stroke-width:1.5}"
    ".base rect{fill:#ffd400;stroke:#222;stroke-width:2}"
    ".axis{stroke:#222;stroke-width:1}.grid{stroke:#ddd;stroke-width:1}"
    ".tick{font-size:11px}.curve{fill:none;stroke:#1f77b4;stroke-width:2}"
    "</style>";

std::string svg_open(double height, const std::string& title, const std::string& extra = "") {
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << px(kWidthPx) << "\" height=\""
        << px(height) << "\" viewBox=\"0 0 " << px(kWidthPx) << ' ' << px(height) << "\" role=\"img\"" << extra
        << ">\n<title>" << xml_escape(title) << "</title>\n"
        << kStyle << "\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
    return out.str();
}

std::string high_mark(double u, double v) {
    return "<path d=\"M" + px(u) + ' ' + px(v - 7) + "L" + px(u + 6.5) + ' ' + px(v + 4.5) + "L" + px(u - 6.5) + ' ' +
           px(v + 4.5) + "Z\"/>";
}
std::string low_mark(double u, double v) {
    return "<circle cx=\"" + px(u) + "\" cy=\"" + px(v) + "\" r=\"4\"/>";
}
std::string base_mark(double u, double v) {
    return "<rect x=\"" + px(u - 7) + "\" y=\"" + px(v - 7) + "\" width=\"14\" height=\"14\"/>";
}

// The base and every point with its mark, <title> and (for small forests) label.
void draw_marks(std::ostringstream& out, const solver::Forest& forest, const Projection& p) {
    const bool labels = forest.points.size() <= kMaxLabelledPoints;
    out << "<g class=\"points\">\n";
    for (const auto& point : forest.points) {
        const double u = p.u(point.at), v = p.v(point.at);
        const bool high = point.level == solver::Level::high;
        out << "<g class=\"point " << (high ? "high" : "low") << "\" data-name=\"" << xml_escape(point.name)
            << "\"><title>" << xml_escape(point.name) << " (" << (high ? "high" : "low") << " level)</title>"
            << (high ? high_mark(u, v) : low_mark(u, v));
        if (labels)
            out << "<text class=\"label\" x=\"" << px(u + 7) << "\" y=\"" << px(v - 6) << "\">"
                << xml_escape(point.name) << "</text>";
        out << "</g>\n";
    }
    out << "</g>\n<g class=\"base\"><title>Base station</title>" << base_mark(p.u(forest.bases.front().at), p.v(forest.bases.front().at))
        << "</g>\n";
}

// A bar of a round number of km, about a fifth of the map wide, bottom left; and for
// wgs84 forests a north arrow bottom right.
void draw_scale(std::ostringstream& out, const Projection& p, solver::Crs crs) {
    const double target_km = (kWidthPx - 2 * kMarginPx) / 5 / p.px_per_km();
    const double bar_km = nice_floor(target_km);
    const double bar_px = bar_km * p.px_per_km();
    const double x = kMarginPx + 8, y = p.map_bottom() - 12;
    out << "<g class=\"scale-bar\"><title>Scale: " << xml_escape(fixed(bar_km, bar_km < 1 ? 1 : 0)) << " km</title>"
        << "<rect x=\"" << px(x - 4) << "\" y=\"" << px(y - 22) << "\" width=\"" << px(bar_px + 8)
        << "\" height=\"30\" fill=\"#fff\" opacity=\".8\"/>"
        << "<path d=\"M" << px(x) << ' ' << px(y - 6) << "V" << px(y) << "H" << px(x + bar_px) << "V" << px(y - 6)
        << "\" fill=\"none\" stroke=\"#222\" stroke-width=\"2\"/>"
        << "<text class=\"legend\" x=\"" << px(x + bar_px / 2) << "\" y=\"" << px(y - 9)
        << "\" text-anchor=\"middle\">" << (bar_km < 1 ? fixed(bar_km, 1) : fixed(bar_km, 0)) << " km</text></g>\n";
    if (crs == solver::Crs::wgs84) {
        const double nx = kWidthPx - kMarginPx - 18, ny = p.map_bottom() - 14;
        out << "<g class=\"north\"><title>North is up</title><path d=\"M" << px(nx) << ' ' << px(ny - 30) << "L"
            << px(nx + 7) << ' ' << px(ny - 12) << "L" << px(nx) << ' ' << px(ny - 16) << "L" << px(nx - 7) << ' '
            << px(ny - 12) << "Z\" fill=\"#222\"/><text class=\"legend\" x=\"" << px(nx) << "\" y=\"" << px(ny + 2)
            << "\" text-anchor=\"middle\">N</text></g>\n";
    }
}

// The row of mark symbols: base, high, low.
void draw_mark_legend(std::ostringstream& out, double y) {
    double x = kMarginPx + 8;
    out << "<g class=\"legend\"><g class=\"base\">" << base_mark(x + 7, y - 4) << "</g><text x=\"" << px(x + 20)
        << "\" y=\"" << px(y) << "\">base station</text>";
    x += 130;
    out << "<g class=\"high\">" << high_mark(x + 7, y - 4) << "</g><text x=\"" << px(x + 20) << "\" y=\"" << px(y)
        << "\">high level (every round)</text>";
    x += 210;
    out << "<g class=\"low\">" << low_mark(x + 7, y - 4) << "</g><text x=\"" << px(x + 20) << "\" y=\"" << px(y)
        << "\">low level (once a day)</text></g>\n";
}

// An arrowhead at the middle of the leg a -> b pointing towards b; none on legs too
// short to hold one.
std::string arrowhead(double ua, double va, double ub, double vb) {
    const double du = ub - ua, dv = vb - va, length = std::hypot(du, dv);
    if (length < 18) return "";
    const double eu = du / length, ev = dv / length;
    const double mu = (ua + ub) / 2, mv = (va + vb) / 2;
    return "<path class=\"arrow\" d=\"M" + px(mu + 6 * eu) + ' ' + px(mv + 6 * ev) + "L" + px(mu - 4 * eu - 4.5 * ev) +
           ' ' + px(mv - 4 * ev + 4.5 * eu) + "L" + px(mu - 4 * eu + 4.5 * ev) + ' ' + px(mv - 4 * ev - 4.5 * eu) +
           "Z\"/>";
}

std::size_t sortie_count(const solver::Plan& plan) {
    std::size_t n = 0;
    for (const auto& round : plan.rounds) n += round.sorties.size();
    return n;
}

std::string draw_map(const solver::Forest& forest, const solver::Plan* plan) {
    const std::size_t legend_rows = plan ? plan->rounds.size() + 2 : 2;
    const Projection p(forest, 1000);
    const double height = p.map_bottom() + 12 + kLegendRowPx * static_cast<double>(legend_rows) + 8;
    std::string title = (plan ? "Route of " : "Forest ") + forest.name;
    if (plan) title += ": " + km_text(plan->total_km) + " over " + std::to_string(plan->rounds.size()) + " rounds";
    std::ostringstream out;
    out << svg_open(height, title, p.data_attributes(forest.crs) + " class=\"" + (plan ? "route" : "forest") + "\"");
    out << "<rect class=\"frame\" x=\"" << px(kMarginPx) << "\" y=\"" << px(kMarginPx) << "\" width=\""
        << px(kWidthPx - 2 * kMarginPx) << "\" height=\"" << px(p.map_bottom() - kMarginPx)
        << "\" fill=\"#f4f8f1\" stroke=\"#cdd8c6\"/>\n";

    if (plan) {
        const auto at = [&](int node) -> Coord {
            return node == 0 ? forest.bases.front().at : forest.points[static_cast<std::size_t>(node - 1)].at;
        };
        out << "<g class=\"sorties\">\n";
        for (std::size_t r = 0; r < plan->rounds.size(); ++r) {
            const auto& sorties = plan->rounds[r].sorties;
            out << "<g class=\"round\" data-round=\"" << r + 1 << "\" stroke=\"" << round_colour(r) << "\" fill=\""
                << round_colour(r) << "\">\n";
            for (std::size_t s = 0; s < sorties.size(); ++s) {
                std::vector<int> nodes{0};
                nodes.insert(nodes.end(), sorties[s].stops.begin(), sorties[s].stops.end());
                std::string d = move_to(p.u(forest.bases.front().at), p.v(forest.bases.front().at));
                std::string arrows;
                for (std::size_t k = 0; k < nodes.size(); ++k) {
                    const Coord a = at(nodes[k]), b = at(k + 1 < nodes.size() ? nodes[k + 1] : 0);
                    if (k + 1 < nodes.size()) d += line_to(p.u(b), p.v(b));
                    arrows += arrowhead(p.u(a), p.v(a), p.u(b), p.v(b));
                }
                out << "<g class=\"sortie-group\" data-round=\"" << r + 1 << "\" data-sortie=\"" << s + 1
                    << "\"><title>Round " << r + 1 << ", sortie " << s + 1 << ": " << km_text(sorties[s].km) << ", "
                    << sorties[s].stops.size() << " stops</title><path class=\"sortie\" d=\"" << d << "Z\"";
                if (s > 0) out << " stroke-dasharray=\"" << kSortieDashes[(s - 1) % kSortieDashes.size()] << "\"";
                out << "/><g class=\"arrows\" stroke=\"none\">" << arrows << "</g></g>\n";
            }
            out << "</g>\n";
        }
        out << "</g>\n";
    }
    draw_marks(out, forest, p);
    draw_scale(out, p, forest.crs);

    double y = p.map_bottom() + 12 + 15;
    if (plan) {
        for (std::size_t r = 0; r < plan->rounds.size(); ++r, y += kLegendRowPx) {
            const auto& round = plan->rounds[r];
            out << "<g class=\"legend round-legend\" data-round=\"" << r + 1 << "\"><path d=\"M" << px(kMarginPx + 8)
                << ' ' << px(y - 4) << "h26\" stroke=\"" << round_colour(r)
                << "\" stroke-width=\"3\"/><text x=\"" << px(kMarginPx + 42) << "\" y=\"" << px(y) << "\">Round "
                << r + 1 << ": " << km_text(round.km) << " in " << round.sorties.size()
                << (round.sorties.size() == 1 ? " sortie" : " sorties");
            if (const auto minutes = solver::flight_minutes(round.km, forest.uav)) out << ", " << fixed(*minutes, 0) << " min";
            if (round.sorties.size() > 1 && round.sorties.size() <= 6) {
                out << " (";
                for (std::size_t s = 0; s < round.sorties.size(); ++s)
                    out << (s ? " + " : "") << fixed(round.sorties[s].km, 1);
                out << ")";
            }
            out << "</text></g>\n";
        }
        out << "<text class=\"legend total\" x=\"" << px(kMarginPx + 42) << "\" y=\"" << px(y)
            << "\" font-weight=\"bold\" data-total-km=\"" << precise(plan->total_km) << "\">Total: "
            << km_text(plan->total_km) << " (" << sortie_count(*plan) << " sorties)</text>\n";
    } else {
        std::size_t high = 0;
        for (const auto& point : forest.points) high += point.level == solver::Level::high;
        out << "<text class=\"legend\" x=\"" << px(kMarginPx + 8) << "\" y=\"" << px(y) << "\">" << high
            << " high and " << forest.points.size() - high << " low points, " << forest.rounds
            << (forest.rounds == 1 ? " round" : " rounds") << " a day</text>\n";
    }
    draw_mark_legend(out, y + kLegendRowPx);
    out << "</svg>\n";
    return out.str();
}

// Ticks 1-2-5 apart covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int target) {
    const double step = nice_ceil((hi - lo) / target);
    std::vector<double> out;
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) out.push_back(t);
    return out;
}

std::string tick_text(double value, double step) {
    const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
    return fixed(value, decimals);
}

}  // namespace

std::string forest_svg(const solver::Forest& forest) { return draw_map(forest, nullptr); }

std::string route_svg(const solver::Forest& forest, const solver::Plan& plan) { return draw_map(forest, &plan); }

std::string convergence_svg(const std::vector<double>& best_km, const std::string& title,
                            const std::vector<double>& lower_bound_km) {
    constexpr double kHeight = 420, kLeft = 78, kRight = 24, kTop = 44, kBottom = 58;
    const double plot_w = kWidthPx - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
    const std::string heading = title.empty() ? std::string("Convergence: best total km per generation") : title;
    std::ostringstream out;
    out << svg_open(kHeight, heading, " class=\"convergence\"");
    out << "<text x=\"" << px(kLeft) << "\" y=\"26\" font-size=\"15\" font-weight=\"bold\">" << xml_escape(heading)
        << "</text>\n";

    const double n = static_cast<double>(best_km.size());
    double lo = best_km.empty() ? 0 : *std::min_element(best_km.begin(), best_km.end());
    for (double bound : lower_bound_km)
        if (std::isfinite(bound)) lo = std::min(lo, bound);
    double hi = best_km.empty() ? 1 : *std::max_element(best_km.begin(), best_km.end());
    if (hi - lo < 1e-9) lo -= std::max(1.0, std::abs(lo) * 0.01), hi += std::max(1.0, std::abs(hi) * 0.01);
    // The y axis runs from tick to tick so the curve never touches the frame unlabelled.
    const double y_step = nice_ceil((hi - lo) / 6);
    lo = std::floor(lo / y_step) * y_step, hi = std::ceil(hi / y_step) * y_step;
    const std::vector<double> y_ticks = ticks(lo, hi, static_cast<int>(std::lround((hi - lo) / y_step)));
    const double x_hi = std::max(n, 2.0);
    std::vector<double> x_ticks = ticks(1, x_hi, 8);
    if (x_ticks.empty() || x_ticks.front() > 1) x_ticks.insert(x_ticks.begin(), 1);
    const double x_step = std::max(1.0, x_ticks.size() > 2 ? x_ticks[2] - x_ticks[1] : 1.0);
    const auto u = [&](double generation) { return kLeft + (generation - 1) / (x_hi - 1) * plot_w; };
    const auto v = [&](double km) { return kTop + (hi - km) / (hi - lo) * plot_h; };

    out << "<g class=\"y-axis\">";
    for (double t : y_ticks)
        out << "<path class=\"grid\" d=\"M" << px(kLeft) << ' ' << px(v(t)) << "h" << px(plot_w) << "\"/><text class=\"tick\" x=\""
            << px(kLeft - 8) << "\" y=\"" << px(v(t) + 4) << "\" text-anchor=\"end\">" << tick_text(t, y_step)
            << "</text>";
    out << "<text x=\"18\" y=\"" << px(kTop + plot_h / 2) << "\" text-anchor=\"middle\" font-size=\"13\" transform=\"rotate(-90 18 "
        << px(kTop + plot_h / 2) << ")\">best total (km)</text></g>\n";
    out << "<g class=\"x-axis\">";
    for (double t : x_ticks)
        out << "<path class=\"axis\" d=\"M" << px(u(t)) << ' ' << px(kTop + plot_h) << "v5\"/><text class=\"tick\" x=\""
            << px(u(t)) << "\" y=\"" << px(kTop + plot_h + 19) << "\" text-anchor=\"middle\">" << tick_text(t, x_step)
            << "</text>";
    out << "<text x=\"" << px(kLeft + plot_w / 2) << "\" y=\"" << px(kHeight - 12)
        << "\" text-anchor=\"middle\" font-size=\"13\">generation</text></g>\n";
    out << "<path class=\"axis\" d=\"M" << px(kLeft) << ' ' << px(kTop) << "V" << px(kTop + plot_h) << "H"
        << px(kLeft + plot_w) << "\" fill=\"none\"/>\n";

    if (best_km.empty()) {
        out << "<text x=\"" << px(kLeft + plot_w / 2) << "\" y=\"" << px(kTop + plot_h / 2)
            << "\" text-anchor=\"middle\" font-size=\"14\" fill=\"#666\">no generations recorded</text>\n";
    } else {
        std::string d;
        for (std::size_t g = 0; g < best_km.size(); ++g)
            d += (g == 0 ? move_to : line_to)(u(static_cast<double>(g + 1)), v(best_km[g]));
        if (best_km.size() == 1) d += "h2";
        // The proven lower bound (branch-and-cut) where known: the gap closes between them.
        std::string bound_d;
        for (std::size_t g = 0; g < lower_bound_km.size() && g < best_km.size(); ++g)
            if (std::isfinite(lower_bound_km[g]))
                bound_d += (bound_d.empty() ? move_to : line_to)(u(static_cast<double>(g + 1)), v(lower_bound_km[g]));
        if (!bound_d.empty())
            out << "<path class=\"bound\" d=\"" << bound_d
                << "\" fill=\"none\" stroke=\"#d62728\" stroke-dasharray=\"5 3\"><title>proven lower bound km</title></path>\n";
        const double last = best_km.back();
        out << "<path class=\"curve\" d=\"" << d << "\"><title>best total km per generation</title></path>\n"
            << "<circle cx=\"" << px(u(n)) << "\" cy=\"" << px(v(last)) << "\" r=\"3.5\" fill=\"#1f77b4\"/>"
            << "<text x=\"" << px(kLeft + plot_w) << "\" y=\"" << px(kTop - 8) << "\" text-anchor=\"end\" font-size=\"13\">best "
            << km_text(last) << " after " << best_km.size() << (best_km.size() == 1 ? " generation" : " generations")
            << "</text>\n";
    }
    out << "</svg>\n";
    return out.str();
}

}  // namespace lookout::api
