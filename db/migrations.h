#pragma once
// The schema, as numbered migrations compiled into the binary, the same numbers on
// SQLite and PostgreSQL. SQLite keeps its version in PRAGMA user_version (and its
// application_id), PostgreSQL in the table lookout_schema.

#include <memory>
#include <string>

#include "db/connection.h"

namespace lookout::db {

// The version a fully migrated database has. Migration i (1-based) brings the version
// from i - 1 to i. PostgreSQL starts with one baseline migration to version 7.
int schema_version();

// Throws Error naming the file or database when it is not a Lookout database this
// binary can use: another application's (its application_id, or tables without a
// schema version), or a schema newer than this binary. Reads only; changes nothing.
void require_compatible(Connection& connection);

// Applies every migration newer than the file's user_version, each in its own
// transaction together with the version bump, with foreign keys off while it runs and
// checked before it commits (SQLite). Idempotent. Throws Error (require_compatible).
// Call it outside a transaction. PostgreSQL: holds pg_advisory_lock from the check to
// the last migration, so binaries starting together on one database migrate it once.
void migrate(Connection& connection);
// migrate() up to target_version only: a file as an older binary left it (tests).
// PostgreSQL: target_version is at least 7.
void migrate_to(Connection& connection, int target_version);

// Opens the database for serving: checks it is ours before changing anything (SQLite:
// not even the journal mode), then (SQLite) switches it to WAL and migrates it.
// location is a file path or a postgresql:// URL.
std::unique_ptr<Connection> open_database(const std::string& location);

}  // namespace lookout::db
