#pragma once
// OGC API - Features (Part 1: Core, GeoJSON) at /ogc: read-only collections forests,
// points, plans and sorties for GIS clients (GDAL's OAPIF driver, QGIS).

#include <vector>

#include "server/routes.h"

namespace lookout::server {

// The routes register_ogc_routes adds, as openapi.yaml spells them.
std::vector<RouteInfo> ogc_route_table();
void register_ogc_routes(Router& router, RouteContext& context);

}  // namespace lookout::server
