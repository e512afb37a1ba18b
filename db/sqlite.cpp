#include "db/sqlite.h"

#include <sqlite3.h>

#include <climits>
#include <string>

namespace lookout::db {
namespace {

[[noreturn]] void throw_error(sqlite3* db, int code, std::string_view what) {
    const int extended = db ? sqlite3_extended_errcode(db) : code;
    std::string message(what);
    message += ": ";
    message += db ? sqlite3_errmsg(db) : sqlite3_errstr(code);
    if ((code & 0xff) == SQLITE_CONSTRAINT &&
        (extended == SQLITE_CONSTRAINT_UNIQUE || extended == SQLITE_CONSTRAINT_PRIMARYKEY))
        throw Conflict(message);
    throw Error(message, code & 0xff, extended);
}

void check(sqlite3* db, int code, std::string_view what) {
    if (code != SQLITE_OK) throw_error(db, code, what);
}

// Enough for every statement of the stores; SQL built from data never reaches it.
constexpr std::size_t kMaxCachedStatements = 64;

// Once per process, before the first connection: SQLite's memory statistics take a
// global mutex on every allocation, which handler threads would contend on.
void configure_sqlite_once() {
    static const bool configured = [] {
        sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0);
        return true;
    }();
    (void)configured;
}

}  // namespace

bool Error::is_busy() const noexcept { return code_ == SQLITE_BUSY || code_ == SQLITE_LOCKED; }

Connection::Connection(const std::string& path, const ConnectionOptions& options) {
    configure_sqlite_once();
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
    if (rc != SQLITE_OK) {
        // sqlite3_open_v2 may hand back a handle even on failure; it must be closed.
        const std::string message = "open " + path + ": " + (db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
        sqlite3_close_v2(db_);
        db_ = nullptr;
        throw Error(message, rc & 0xff, rc);
    }
    sqlite3_extended_result_codes(db_, 1);
    try {
        check(db_, sqlite3_busy_timeout(db_, options.busy_timeout_ms), "busy_timeout");
        exec("PRAGMA journal_mode = WAL");
        exec("PRAGMA foreign_keys = ON");
        exec(options.synchronous_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
    } catch (...) {
        sqlite3_close_v2(db_);
        db_ = nullptr;
        throw;
    }
}

Connection::~Connection() {
    for (auto& [sql, stmt] : cache_) sqlite3_finalize(stmt);
    // Statements are RAII too and gone by now; close_v2 would defer if one leaked.
    sqlite3_close_v2(db_);
}

sqlite3_stmt* Connection::take_cached(std::string_view sql) {
    const auto it = cache_.find(sql);
    if (it == cache_.end()) return nullptr;
    sqlite3_stmt* stmt = it->second;
    cache_.erase(it);
    return stmt;
}

void Connection::give_back(std::string_view sql, sqlite3_stmt* stmt) noexcept {
    sqlite3_reset(stmt);
    sqlite3_clear_bindings(stmt);
    // A second Statement of the same SQL alive at once, or a full cache: finalize.
    if (cache_.size() >= kMaxCachedStatements || cache_.count(sql)) {
        sqlite3_finalize(stmt);
        return;
    }
    try {
        cache_.emplace(std::string(sql), stmt);
    } catch (...) {
        sqlite3_finalize(stmt);
    }
}

void Connection::exec(const char* sql) {
    char* message = nullptr;
    const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
    if (rc != SQLITE_OK) {
        const std::string text = message ? message : sqlite3_errstr(rc);
        sqlite3_free(message);
        throw Error(std::string("exec: ") + text, rc & 0xff, sqlite3_extended_errcode(db_));
    }
}

std::int64_t Connection::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

int Connection::changes() const { return sqlite3_changes(db_); }

bool Connection::autocommit() const { return sqlite3_get_autocommit(db_) != 0; }

Statement::Statement(Connection& connection, std::string_view sql) : connection_(connection), sql_(sql) {
    stmt_ = connection_.take_cached(sql_);
    if (stmt_) return;
    if (sql.size() > static_cast<std::size_t>(INT_MAX)) throw Error("statement too long", SQLITE_TOOBIG, SQLITE_TOOBIG);
    check(connection_.handle(),
          sqlite3_prepare_v3(connection_.handle(), sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                             &stmt_, nullptr),
          "prepare");
}

Statement::~Statement() {
    if (stmt_) connection_.give_back(sql_, stmt_);
}

Statement& Statement::bind(int index, std::int64_t value) {
    check(connection_.handle(), sqlite3_bind_int64(stmt_, index, value), "bind");
    return *this;
}

Statement& Statement::bind(int index, double value) {
    check(connection_.handle(), sqlite3_bind_double(stmt_, index, value), "bind");
    return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
    check(connection_.handle(),
          sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
          "bind");
    return *this;
}

Statement& Statement::bind_null(int index) {
    check(connection_.handle(), sqlite3_bind_null(stmt_, index), "bind");
    return *this;
}

bool Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw_error(connection_.handle(), rc, "step");
}

void Statement::run() {
    while (step()) {
    }
}

void Statement::reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

std::int64_t Statement::column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }

int Statement::column_int(int column) const { return sqlite3_column_int(stmt_, column); }

double Statement::column_double(int column) const { return sqlite3_column_double(stmt_, column); }

std::string Statement::column_text(int column) const {
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
    if (!text) return {};
    return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::optional<std::int64_t> Statement::column_optional_int64(int column) const {
    if (is_null(column)) return std::nullopt;
    return column_int64(column);
}

std::optional<double> Statement::column_optional_double(int column) const {
    if (is_null(column)) return std::nullopt;
    return column_double(column);
}

std::optional<std::string> Statement::column_optional_text(int column) const {
    if (is_null(column)) return std::nullopt;
    return column_text(column);
}

Transaction::Transaction(Connection& connection) : connection_(connection) {
    nested_ = !connection_.autocommit();
    connection_.exec(nested_ ? "SAVEPOINT lookout_nested" : "BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
    if (done_) return;
    // Destructors never throw: a failed rollback leaves SQLite to roll back on close.
    try {
        if (nested_)
            connection_.exec("ROLLBACK TO lookout_nested; RELEASE lookout_nested");
        else
            connection_.exec("ROLLBACK");
    } catch (...) {
    }
}

void Transaction::commit() {
    connection_.exec(nested_ ? "RELEASE lookout_nested" : "COMMIT");
    done_ = true;
}

}  // namespace lookout::db
