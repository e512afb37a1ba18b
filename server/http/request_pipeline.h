#pragma once
// What runs around every route handler on the transport, in order: the guard on the
// request head (before httplib reads a body, also for "Expect: 100-continue"), the one
// error mapping, and the access log line with the request's time.

#include <cstddef>

#include "server/http/request_guard.h"

namespace httplib {
class Server;
}  // namespace httplib

namespace lookout::server {

struct PipelineSettings {
    RequestGuard guard;
    int keep_alive_timeout_s = 0;
    std::size_t max_requests_per_connection = 0;
};

void install_request_pipeline(httplib::Server& http, const PipelineSettings& settings);

}  // namespace lookout::server
