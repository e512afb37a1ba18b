#pragma once
// The handlers behind route_table(), grouped by resource. Internal to server/.

#include "server/http/http_support.h"
#include "server/routes.h"

namespace lookout::server {

// forest_routes.cpp
void list_forests(RouteContext&, const httplib::Request&, httplib::Response&);
void create_forest(RouteContext&, const httplib::Request&, httplib::Response&);
void get_forest(RouteContext&, const httplib::Request&, httplib::Response&);
void patch_forest(RouteContext&, const httplib::Request&, httplib::Response&);
void delete_forest(RouteContext&, const httplib::Request&, httplib::Response&);
void list_points(RouteContext&, const httplib::Request&, httplib::Response&);
void create_point(RouteContext&, const httplib::Request&, httplib::Response&);
void get_point(RouteContext&, const httplib::Request&, httplib::Response&);
void patch_point(RouteContext&, const httplib::Request&, httplib::Response&);
void delete_point(RouteContext&, const httplib::Request&, httplib::Response&);
void forest_geojson(RouteContext&, const httplib::Request&, httplib::Response&);

// fleet_routes.cpp
void list_bases(RouteContext&, const httplib::Request&, httplib::Response&);
void create_base(RouteContext&, const httplib::Request&, httplib::Response&);
void get_base(RouteContext&, const httplib::Request&, httplib::Response&);
void patch_base(RouteContext&, const httplib::Request&, httplib::Response&);
void delete_base(RouteContext&, const httplib::Request&, httplib::Response&);
void list_zones(RouteContext&, const httplib::Request&, httplib::Response&);
void create_zone(RouteContext&, const httplib::Request&, httplib::Response&);
void get_zone(RouteContext&, const httplib::Request&, httplib::Response&);
void patch_zone(RouteContext&, const httplib::Request&, httplib::Response&);
void delete_zone(RouteContext&, const httplib::Request&, httplib::Response&);

// plan_routes.cpp
void create_plan(RouteContext&, const httplib::Request&, httplib::Response&);
void list_forest_plans(RouteContext&, const httplib::Request&, httplib::Response&);
void list_plans(RouteContext&, const httplib::Request&, httplib::Response&);
void get_plan(RouteContext&, const httplib::Request&, httplib::Response&);
void cancel_plan(RouteContext&, const httplib::Request&, httplib::Response&);
void plan_geojson(RouteContext&, const httplib::Request&, httplib::Response&);
void plan_convergence(RouteContext&, const httplib::Request&, httplib::Response&);

}  // namespace lookout::server
