#include "server/http/http_support.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "db/connection.h"
#include "server/http/errors.h"

namespace lookout::server {
namespace {

constexpr int kDefaultLimit = 50;
constexpr int kMaxLimit = 200;

std::optional<std::int64_t> parse_int64(std::string_view text) {
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
    return value;
}

}  // namespace

std::int64_t path_id(const Request& request, std::size_t index, const char* what) {
    const std::string text = request.path_capture(index);
    const auto value = parse_int64(text);
    if (!value) throw NotFound(std::string(what) + " " + text);
    return *value;
}

std::optional<std::int64_t> query_integer(const Request& request, const char* name) {
    if (!request.has_param(name)) return std::nullopt;
    const auto value = parse_int64(request.get_param_value(name));
    if (!value || *value < 0)
        throw BadQueryParameter(std::string("query parameter '") + name + "' must be a non-negative integer");
    return value;
}

int query_limit(const Request& request) {
    const auto limit = query_integer(request, "limit");
    if (!limit) return kDefaultLimit;
    if (*limit < 1 || *limit > kMaxLimit)
        throw BadQueryParameter("query parameter 'limit' must be between 1 and " + std::to_string(kMaxLimit));
    return static_cast<int>(*limit);
}

std::optional<std::int64_t> query_cursor(const Request& request) {
    if (!request.has_param("cursor")) return std::nullopt;
    const auto cursor = parse_int64(request.get_param_value("cursor"));
    if (!cursor || *cursor < 0)
        throw BadQueryParameter("query parameter 'cursor' must be a next_cursor value from an earlier page");
    return cursor;
}

std::string media_type(const Request& request) {
    std::string type = request.get_header_value("Content-Type");
    type = type.substr(0, type.find(';'));
    type.erase(std::remove_if(type.begin(), type.end(), [](unsigned char c) { return std::isspace(c); }), type.end());
    std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
    return type;
}

void require_media_type(const Request& request, std::initializer_list<std::string_view> accepted) {
    const std::string type = media_type(request);
    if (std::find(accepted.begin(), accepted.end(), type) != accepted.end()) return;
    std::string list;
    for (auto name : accepted) list += (list.empty() ? "" : ", ") + std::string(name);
    throw UnsupportedMediaType("Content-Type " + (type.empty() ? std::string("(none)") : "'" + type + "'") +
                               " is not accepted here; send " + list);
}

void send_json(Response& response, int status, const nlohmann::json& body, const char* content_type) {
    send_text(response, status, body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), content_type);
}

void send_text(Response& response, int status, std::string body, const char* content_type) {
    response.status = status;
    response.set_content(std::move(body), content_type);
}

std::string entity_tag(std::string_view body) {
    std::uint64_t hash = 14695981039346656037ull;
    for (unsigned char c : body) hash = (hash ^ c) * 1099511628211ull;
    static constexpr char kHex[] = "0123456789abcdef";
    std::string tag(18, '"');
    for (int i = 0; i < 16; ++i) tag[static_cast<std::size_t>(16 - i)] = kHex[(hash >> (4 * i)) & 0xf];
    return tag;
}

bool none_match(const Request& request, std::string_view etag) {
    if (!request.has_header("If-None-Match")) return false;
    const std::string header = request.get_header_value("If-None-Match");
    std::string_view rest = header;
    while (!rest.empty()) {
        const std::size_t comma = rest.find(',');
        std::string_view tag = rest.substr(0, comma);
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
        while (!tag.empty() && (tag.front() == ' ' || tag.front() == '\t')) tag.remove_prefix(1);
        while (!tag.empty() && (tag.back() == ' ' || tag.back() == '\t')) tag.remove_suffix(1);
        if (tag.substr(0, 2) == "W/") tag.remove_prefix(2);
        if (tag == "*" || tag == etag) return true;
    }
    return false;
}

void send_immutable(const Request& request,
                    Response& response,
                    std::string body,
                    const char* content_type,
                    const std::string& etag) {
    response.set_header("ETag", etag);
    // private: with API keys a shared cache must not hand one client's answer to another.
    response.set_header("Cache-Control", "private, max-age=86400, immutable");
    if (none_match(request, etag)) {
        response.status = 304;
        return;
    }
    send_text(response, 200, std::move(body), content_type);
}

}  // namespace lookout::server
