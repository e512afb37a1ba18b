#include "db/snapshots.h"

#include "db/store_sql.h"

namespace lookout::db {

std::string content_hash(std::string_view text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const unsigned char c : text) {
        hash ^= c;
        hash *= 1099511628211ull;
    }
    static const char* hex = "0123456789abcdef";
    std::string digits(16, '0');
    for (int i = 15; i >= 0; --i) {
        digits[static_cast<std::size_t>(i)] = hex[hash & 15];
        hash >>= 4;
    }
    return digits;
}

std::int64_t store_snapshot(Connection& connection, ForestId forest, std::string_view forest_json) {
    const std::string hash = content_hash(forest_json);
    Statement existing(connection,
                       "SELECT id FROM forest_snapshots WHERE forest_id = ? AND content_hash = ? AND forest_json = ?");
    existing.bind(1, raw(forest)).bind(2, hash).bind(3, forest_json);
    if (existing.step()) return existing.column_int64(0);
    Statement insert(connection,
                     "INSERT INTO forest_snapshots (forest_id, content_hash, forest_json) VALUES (?, ?, ?) RETURNING id");
    insert.bind(1, raw(forest)).bind(2, hash).bind(3, forest_json);
    return *returned_id(insert);
}

int delete_unused_snapshots(Connection& connection, ForestId forest) {
    Statement remove(connection,
                     "DELETE FROM forest_snapshots WHERE forest_id = ? AND NOT EXISTS "
                     "(SELECT 1 FROM plans WHERE plans.snapshot_id = forest_snapshots.id)");
    remove.bind(1, raw(forest)).run();
    return connection.changes();
}

}  // namespace lookout::db
