#pragma once
// The one place that turns exceptions and error statuses into HTTP responses:
// application/problem+json (RFC 9457) with the offending fields.

#include <cstddef>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "api/problem.h"

#include "server/http/exchange.h"

namespace lookout::server {

// A problem plus the headers that belong with it (Allow, Retry-After).
struct MappedError {
    api::Problem problem;
    std::vector<std::pair<std::string, std::string>> headers;
};

// The status and body for an exception. Unknown exceptions give a generic 500 whose
// body says nothing of the exception; the caller logs it. internal is set for those.
MappedError map_exception(std::exception_ptr error, bool* internal = nullptr);

// The generic problem for a bare status (404 for an unknown path, 413, ...).
api::Problem problem_for_status(int status);

// Writes the problem as the response (status, headers, problem+json body).
void send_problem(Response& response, const MappedError& error);

// Installs the exception handler (map_exception, logging internal errors with spdlog
// but never sending their text; nothing escapes it) and an error handler that gives
// every other >= 400 response without a body a problem+json body (a 413 names
// max_body_bytes when it is not 0).
void install_error_mapping(httplib::Server& server, std::size_t max_body_bytes = 0);

}  // namespace lookout::server
