#pragma once
// Field errors, validation failures and RFC 9457 problem documents.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookout::api {

// One problem with one field of a request body; `pointer` is an RFC 6901 JSON pointer
// into the body ("" for the body as a whole).
struct FieldError {
    std::string pointer;
    std::string detail;
    bool operator==(const FieldError&) const = default;
};

// The body cannot be accepted. status 400: malformed (bad JSON, wrong types, unknown
// fields); 422: well-formed but meaningless (an unreachable point, rounds < 1).
class ValidationError : public std::runtime_error {
  public:
    ValidationError(int status, std::string title, std::vector<FieldError> errors);
    int status() const { return status_; }
    const std::string& title() const { return title_; }
    const std::vector<FieldError>& errors() const { return errors_; }

  private:
    int status_;
    std::string title_;
    std::vector<FieldError> errors_;
};

// An RFC 9457 problem document (application/problem+json).
struct Problem {
    int status = 500;
    std::string title;
    std::string detail;
    std::vector<FieldError> errors;
};

inline constexpr const char* kProblemContentType = "application/problem+json";

// {"type", "title", "status", "detail", "errors": [{"pointer", "detail"}]}; `type` is
// "about:blank" for plain HTTP statuses and a lookout URN for field errors.
nlohmann::json to_json(const Problem& problem);

// The problem a ValidationError stands for.
Problem to_problem(const ValidationError& error);

// Escapes one reference token of a JSON pointer (RFC 6901: ~ -> ~0, / -> ~1).
std::string pointer_token(const std::string& token);

}  // namespace lookout::api
