#pragma once
// Helpers the route handlers share: ids from the path, query parameters, content types
// and JSON responses. Included only by the server/*.cpp files that handle requests.

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "db/ids.h"
#include "server/http/exchange.h"

namespace lookout::server {

// The n-th captured id of the path (1-based). A number too large for an id is no row:
// NotFound naming `what` ("forest").
std::int64_t path_id(const Request& request, std::size_t index, const char* what);
inline db::ForestId forest_id(const Request& request) {
    return db::ForestId{path_id(request, 1, "forest")};
}
inline db::JobId plan_id(const Request& request) { return db::JobId{path_id(request, 1, "plan")}; }

// ?limit= (default 50, 1..200) and ?cursor= (an opaque token from next_cursor).
int query_limit(const Request& request);
std::optional<std::int64_t> query_cursor(const Request& request);
// An integer query parameter, e.g. forest_id; BadQueryParameter when malformed.
std::optional<std::int64_t> query_integer(const Request& request, const char* name);

// The media type of the body without parameters, lower case ("application/json").
std::string media_type(const Request& request);
// UnsupportedMediaType unless the body's media type is one of `accepted`.
void require_media_type(const Request& request, std::initializer_list<std::string_view> accepted);

// The body as JSON; text that is not valid UTF-8 (it can only come from a client) is
// replaced by U+FFFD instead of making dump() throw.
void send_json(Response& response, int status, const nlohmann::json& body,
               const char* content_type = "application/json");
void send_text(Response& response, int status, std::string body, const char* content_type);

// A strong entity tag for a body: a quoted 64-bit FNV-1a hash in hex.
std::string entity_tag(std::string_view body);
// True when the request's If-None-Match lists `etag` (or is "*"); weak tags compare by
// their opaque part, as RFC 9110 §13.1.2 asks for GET.
bool none_match(const Request& request, std::string_view etag);
// Answers with a representation that will never change (a finished plan and its views):
// ETag and Cache-Control, then 304 without a body when the client has it, else `status`
// with the body.
void send_immutable(const Request& request,
                    Response& response,
                    std::string body,
                    const char* content_type,
                    const std::string& etag);

}  // namespace lookout::server
