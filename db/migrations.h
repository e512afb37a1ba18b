#pragma once
// The schema, as numbered migrations compiled into the binary.

#include <span>
#include <string_view>

#include "db/sqlite.h"

namespace lookout::db {

// Migration i (1-based) brings PRAGMA user_version from i - 1 to i.
std::span<const std::string_view> migrations();

// The user_version a fully migrated database has.
int schema_version();

// Applies every migration newer than the file's user_version, each in its own
// transaction together with the version bump. Idempotent. Throws Error when the file is
// newer than this binary.
void migrate(Connection& connection);

}  // namespace lookout::db
