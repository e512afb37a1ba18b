#pragma once
// RAII wrappers around SQLite (shaped like SQLiteCpp): Connection, Statement, Transaction,
// and the typed errors of the db layer. sqlite3.h stays out of this header.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace lookout::db {

// Any SQLite failure. code is the primary result code (SQLITE_BUSY = 5, ...),
// extended_code the extended one (SQLITE_CONSTRAINT_UNIQUE, ...), system_errno the
// errno of the failed system call behind an I/O error (0 when there was none).
class Error : public std::runtime_error {
  public:
    Error(const std::string& message, int code, int extended_code, int system_errno = 0)
        : std::runtime_error(message), code_(code), extended_code_(extended_code), system_errno_(system_errno) {}
    int code() const noexcept { return code_; }
    int extended_code() const noexcept { return extended_code_; }
    int system_errno() const noexcept { return system_errno_; }
    // True for SQLITE_BUSY and SQLITE_LOCKED: another writer held the lock too long.
    bool is_busy() const noexcept;
    // True when the disk (or the file size limit) is full: SQLITE_FULL, or an I/O error
    // whose errno is ENOSPC, EDQUOT or EFBIG.
    bool is_storage_full() const noexcept;
    // True when the file cannot be written through this connection: SQLITE_READONLY,
    // SQLITE_CANTOPEN, or another I/O error. A connection that saw one reopens (below).
    bool is_storage_unavailable() const noexcept;

  private:
    int code_;
    int extended_code_;
    int system_errno_;
};

// The row asked for does not exist. The message names it ("forest 12").
class NotFound : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The write contradicts the stored state: a duplicate name, a delete while a plan runs.
class Conflict : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// How a Connection opens its file.
struct ConnectionOptions {
    int busy_timeout_ms = 5000;
    // FULL: a commit is durable before it returns, also across power loss.
    bool synchronous_full = true;
    // false: leave the file's journal mode alone (checking a file before changing it).
    bool set_wal = true;
};

// One open database file. Not thread-safe: each thread owns its own Connection.
// The constructor creates the file if needed and sets WAL, foreign_keys=ON,
// busy_timeout and synchronous. Throws Error; messages name the file.
class Connection {
  public:
    explicit Connection(std::string path, const ConnectionOptions& options = {});
    ~Connection();
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;

    // Runs SQL without parameters (several statements allowed). Only for fixed SQL
    // (pragmas, migrations, BEGIN/COMMIT); everything with values goes through Statement.
    void exec(const char* sql);
    std::int64_t last_insert_rowid() const;
    // Rows changed by the last INSERT, UPDATE or DELETE.
    int changes() const;
    // True outside any explicit transaction.
    bool autocommit() const;
    sqlite3* handle() const noexcept { return db_; }
    const std::string& path() const noexcept { return path_; }

    // A connection opened while the file could not be written (permissions, a
    // read-only mount) stays read-only after the file becomes writable again, and one
    // that saw an I/O error may hold a bad descriptor. True for those: reopen() then
    // gives a connection as good as a new one.
    bool needs_reopen() const;
    // True when no Statement of this connection is alive and no transaction is open:
    // reopen() is safe.
    bool idle() const;
    // Closes and opens the file again, in place (references to this Connection stay
    // valid). Requires idle(). Throws Error, leaving the old connection as it was.
    void reopen();

  private:
    friend class Statement;
    // Throws the Error (or Conflict) for a failed call, remembering failures that
    // call for a reopen.
    [[noreturn]] void fail(int code, std::string_view what);
    // Prepared statements kept for reuse, by SQL text: prepare costs more than most of
    // our queries. A Statement takes its entry while alive and gives it back reset.
    sqlite3_stmt* take_cached(std::string_view sql);
    void give_back(std::string_view sql, sqlite3_stmt* stmt) noexcept;

    std::string path_;
    ConnectionOptions options_;
    sqlite3* db_ = nullptr;
    std::map<std::string, sqlite3_stmt*, std::less<>> cache_;
    int live_statements_ = 0;
    bool broken_ = false;
};

// A prepared statement. Parameters are 1-based, columns 0-based, as in SQLite.
// Statements of the same SQL text on one Connection are prepared once and reused.
class Statement {
  public:
    Statement(Connection& connection, std::string_view sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
    Statement& bind(int index, double value);
    Statement& bind(int index, std::string_view value);
    Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
    Statement& bind(int index, const std::string& value) { return bind(index, std::string_view(value)); }
    Statement& bind_null(int index);
    template <class T>
    Statement& bind(int index, const std::optional<T>& value) {
        return value ? bind(index, *value) : bind_null(index);
    }

    // Advances to the next row: true while there is one. Throws Error (Conflict for a
    // UNIQUE or PRIMARY KEY violation).
    bool step();
    // Runs a statement that returns no rows.
    void run();
    // Ready to run again with new bindings.
    void reset();

    bool is_null(int column) const;
    std::int64_t column_int64(int column) const;
    int column_int(int column) const;
    double column_double(int column) const;
    std::string column_text(int column) const;
    std::optional<std::int64_t> column_optional_int64(int column) const;
    std::optional<double> column_optional_double(int column) const;
    std::optional<std::string> column_optional_text(int column) const;

  private:
    void check(int code);

    Connection& connection_;
    std::string sql_;
    sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT; the destructor rolls back unless commit() ran.
// Inside an open transaction it nests as a SAVEPOINT, so store functions that need
// atomicity can open one whether or not the caller already did.
class Transaction {
  public:
    explicit Transaction(Connection& connection);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;

    void commit();

  private:
    Connection& connection_;
    bool nested_ = false;
    bool done_ = false;
};

}  // namespace lookout::db
