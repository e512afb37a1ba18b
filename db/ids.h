#pragma once
// Strong ids: a ForestId cannot be passed where a JobId is meant.

#include <cstdint>

namespace lookout::db {

enum class ForestId : std::int64_t {};
enum class PointId : std::int64_t {};
enum class JobId : std::int64_t {};
enum class BaseId : std::int64_t {};
enum class ZoneId : std::int64_t {};

// The raw value, for binding and rendering.
constexpr std::int64_t raw(ForestId id) { return static_cast<std::int64_t>(id); }
constexpr std::int64_t raw(PointId id) { return static_cast<std::int64_t>(id); }
constexpr std::int64_t raw(JobId id) { return static_cast<std::int64_t>(id); }
constexpr std::int64_t raw(BaseId id) { return static_cast<std::int64_t>(id); }
constexpr std::int64_t raw(ZoneId id) { return static_cast<std::int64_t>(id); }

}  // namespace lookout::db
