#include "server/http/request_pipeline.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <string>

#include "server/http/error_mapping.h"

namespace lookout::server {
namespace {

using Clock = std::chrono::steady_clock;

// When the request on this thread reached routing; httplib serves a request on one
// thread from routing to logging, so a thread-local is enough to time it.
thread_local Clock::time_point request_started;
thread_local bool request_timed = false;

// The decoded path as one log line: control bytes (a %0A in the URL) escaped.
std::string printable(const std::string& text) {
    std::string out;
    for (unsigned char c : text) {
        if (c < 0x20 || c == 0x7f) {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

}  // namespace

void install_request_pipeline(httplib::Server& http, const PipelineSettings& settings) {
    http.set_keep_alive_timeout(settings.keep_alive_timeout_s);
    http.set_keep_alive_max_count(settings.max_requests_per_connection);
    http.set_payload_max_length(settings.guard.max_body_bytes);

    // The API key and the body's framing and size are checked on the headers, before
    // httplib reads a body (httplib 0.11.4 lets chunked bodies slip past the payload limit,
    // compressed ones can expand without bound). A client that waits for
    // "100 Continue" is refused before it sends the body at all.
    auto guard = std::make_shared<const RequestGuard>(settings.guard);
    http.set_expect_100_continue_handler([guard](const httplib::Request& request, httplib::Response& response) {
        request_started = Clock::now();
        request_timed = true;
        return refuse_before_body(request, response, *guard) ? response.status : 100;
    });
    http.set_pre_routing_handler([guard](const httplib::Request& request, httplib::Response& response) {
        if (!request_timed) request_started = Clock::now();
        request_timed = true;
        return refuse_before_body(request, response, *guard) ? httplib::Server::HandlerResponse::Handled
                                                             : httplib::Server::HandlerResponse::Unhandled;
    });
    install_error_mapping(http, settings.guard.max_body_bytes);
    http.set_logger([](const httplib::Request& request, const httplib::Response& response) {
        const double ms =
            request_timed ? std::chrono::duration<double, std::milli>(Clock::now() - request_started).count() : 0.0;
        request_timed = false;
        spdlog::info("{} {} {} {:.1f}ms", request.method, printable(request.path), response.status, ms);
    });
}

}  // namespace lookout::server
