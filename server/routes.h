#pragma once
// The REST API v1: the table of routes and their registration on the transport.

#include <memory>
#include <string>
#include <vector>

#include "server/http/exchange.h"

namespace lookout::server {

class JobQueue;
class PlanCache;
class ThreadConnections;
struct Config;

// What every handler may use. Handlers parse (api), read and write (db) and render
// (api); they never solve.
struct RouteContext {
    const Config& config;
    ThreadConnections& connections;
    JobQueue& queue;
    // Finished plan documents kept in memory; null: every GET reads the database.
    std::shared_ptr<PlanCache> plans;
};

// A route's handler.
using Handler = void (*)(RouteContext&, const Request&, Response&);

// A registered route: method and path as openapi.yaml spells them ("/v1/forests/{id}").
struct RouteInfo {
    std::string method;
    std::string path;
};

// Every route the server registers, in registration order. openapi.yaml must describe
// each of them (a test checks).
std::vector<RouteInfo> route_table();

// Registers every route, plus a 405 answer (with Allow) for the other methods of each
// known path. `context` must outlive the server.
void register_routes(Router& router, RouteContext& context);

}  // namespace lookout::server
