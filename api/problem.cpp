#include "api/problem.h"

namespace lookout::api {

ValidationError::ValidationError(int status, std::string title, std::vector<FieldError> errors)
    : std::runtime_error(title), status_(status), title_(std::move(title)), errors_(std::move(errors)) {}

nlohmann::json to_json(const Problem& problem) {
    nlohmann::json body = {
        {"type", problem.errors.empty() ? "about:blank" : "urn:lookout:problem:invalid-fields"},
        {"title", problem.title},
        {"status", problem.status},
    };
    if (!problem.detail.empty()) body["detail"] = problem.detail;
    if (!problem.errors.empty()) {
        auto& errors = body["errors"] = nlohmann::json::array();
        for (const FieldError& e : problem.errors)
            errors.push_back({{"pointer", e.pointer}, {"detail", e.detail}});
    }
    return body;
}

Problem to_problem(const ValidationError& error) {
    Problem problem{error.status(), error.title(), "", error.errors()};
    // A one-line summary so a client that shows only `detail` still says what is wrong.
    if (!error.errors().empty()) {
        const FieldError& first = error.errors().front();
        problem.detail = (first.pointer.empty() ? std::string("body") : first.pointer) + ": " + first.detail;
        if (error.errors().size() > 1)
            problem.detail += " (and " + std::to_string(error.errors().size() - 1) + " more)";
    }
    return problem;
}

std::string pointer_token(const std::string& token) {
    std::string out;
    for (char c : token) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

}  // namespace lookout::api
