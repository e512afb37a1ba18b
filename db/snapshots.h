#pragma once
// The forest copies plans keep (forest_snapshots): one row per forest and content,
// shared by every plan asked of that forest while it had that content. Used by
// JobStore and by the migration that introduced the table.

#include <cstdint>
#include <string>
#include <string_view>

#include "db/ids.h"
#include "db/connection.h"

namespace lookout::db {

// A stable 64-bit FNV-1a of the text, as 16 hex digits (the lookup key; rows are still
// compared by their full text, so a collision cannot mix two forests up).
std::string content_hash(std::string_view text);

// The id of the snapshot of forest with exactly this text, inserted when there is none.
// Callers hold ForestStore::lock(forest) (JobStore::create does): two replicas storing
// the same content then share one row. Without the lock the worst case is two equal
// rows, each right for its plan (no unique index to fail on).
std::int64_t store_snapshot(Connection& connection, ForestId forest, std::string_view forest_json);

// Deletes the snapshots of forest that no plan references any more; the number deleted.
int delete_unused_snapshots(Connection& connection, ForestId forest);

}  // namespace lookout::db
