#pragma once
// The view routes: the dashboard (GET /, /static/*), pictures (route.svg,
// convergence.svg, map.svg), mission files (QGroundControl .plan, .waypoints), KML, and
// CORS for other web dashboards.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/routes.h"

namespace lookout::server {

// Which other web origins may call the API from a browser.
class CorsPolicy {
  public:
    // Origins as browsers send them ("https://ops.example.org", "http://localhost:5173");
    // "*" allows any origin. Empty: no cross-origin access (same-origin pages still work).
    explicit CorsPolicy(std::vector<std::string> allowed_origins = {});

    bool enabled() const { return !allowed_.empty(); }
    bool allows(std::string_view origin) const;
    // Headers for a response to a request from `origin` (empty when it is not allowed):
    // Access-Control-Allow-Origin, Access-Control-Expose-Headers (Location, Retry-After,
    // Content-Disposition) and Vary: Origin.
    std::vector<std::pair<std::string, std::string>> response_headers(std::string_view origin) const;
    // The extra headers of a preflight answer: Allow-Methods, Allow-Headers, Max-Age.
    std::vector<std::pair<std::string, std::string>> preflight_headers() const;

  private:
    std::vector<std::string> allowed_;
    bool any_ = false;
};

struct ViewOptions {
    std::vector<std::string> cors_origins;  // --cors-origin, repeatable
};

// The routes registered by register_view_routes, as openapi.yaml spells them.
std::vector<RouteInfo> view_route_table();

// Registers the view routes (with 405 + Allow for their other methods), answers
// OPTIONS preflights on every path, and installs the post-routing handler that adds the
// CORS headers to every response, errors included; so the server must not install a
// post-routing handler of its own. `context` must outlive the server.
void register_view_routes(Router& router, RouteContext& context, const ViewOptions& options);

}  // namespace lookout::server
