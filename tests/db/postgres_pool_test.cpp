// Connection pools, reconnecting after the server restarts, and LISTEN/NOTIFY, on real
// PostgreSQL servers (the shared fixture one, and the test's own where it restarts it).

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "db/pool.h"
#include "tests/db/own_postgres_server.h"
#include "tests/support/postgres.h"
#include "tests/support/temp_dir.h"

namespace lookout::db {
namespace {

using namespace std::chrono_literals;

std::int64_t backend_pid(Connection& connection) {
    Statement pid(connection, "SELECT pg_backend_pid()");
    EXPECT_TRUE(pid.step());
    return pid.column_int64(0);
}

TEST(ConnectionPool, GivesAReturnedConnectionOutAgain) {
    testing::PostgresDatabase database;
    ConnectionPool pool(database.url(), 2);
    std::int64_t first = 0;
    {
        auto connection = pool.acquire(1s);
        first = backend_pid(*connection);
    }
    auto again = pool.acquire(1s);
    EXPECT_EQ(backend_pid(*again), first);
    EXPECT_EQ(pool.open_connections(), 1);
}

TEST(ConnectionPool, ExhaustedIsBusyAfterTheWait) {
    testing::PostgresDatabase database;
    ConnectionPool pool(database.url(), 2);
    auto one = pool.acquire(1s);
    auto two = pool.acquire(1s);
    const auto start = std::chrono::steady_clock::now();
    try {
        pool.acquire(200ms);
        FAIL() << "a third connection from a pool of 2";
    } catch (const Error& e) {
        EXPECT_TRUE(e.is_busy()) << e.what();
        EXPECT_FALSE(e.is_storage_unavailable());
    }
    EXPECT_GE(std::chrono::steady_clock::now() - start, 200ms);
    EXPECT_EQ(pool.open_connections(), 2);
}

TEST(ConnectionPool, AWaiterGetsTheConnectionAnotherThreadReturns) {
    testing::PostgresDatabase database;
    ConnectionPool pool(database.url(), 1);
    auto held = std::make_optional(pool.acquire(1s));
    std::thread returner([&] {
        std::this_thread::sleep_for(100ms);
        held.reset();
    });
    auto connection = pool.acquire(5s);
    EXPECT_EQ(connection->dialect(), Dialect::postgresql);
    returner.join();
}

TEST(ConnectionPool, AConnectionReturnedInATransactionIsRolledBack) {
    testing::PostgresDatabase database;
    ConnectionPool pool(database.url(), 1);
    {
        auto connection = pool.acquire(1s);
        connection->exec("CREATE TABLE t (v BIGINT)");
        connection->exec("BEGIN");
        connection->exec("INSERT INTO t VALUES (1)");
    }
    auto connection = pool.acquire(1s);
    EXPECT_TRUE(connection->autocommit());
    Statement count(*connection, "SELECT count(*) FROM t");
    ASSERT_TRUE(count.step());
    EXPECT_EQ(count.column_int(0), 0);
}

TEST(ConnectionPool, AServerThatIsNotThereIsUnavailableAndFreesTheSlot) {
    ConnectionOptions options;
    options.connect_timeout_s = 1;
    ConnectionPool pool("postgresql://postgres@127.0.0.1:1/nothing", 1, options);
    for (int attempt = 0; attempt < 2; ++attempt) {
        try {
            pool.acquire(100ms);
            FAIL() << "connected to port 1";
        } catch (const Error& e) {
            EXPECT_TRUE(e.is_storage_unavailable()) << e.what();
        }
    }
    EXPECT_EQ(pool.open_connections(), 0);
}

TEST(ConnectionPool, WorksOnSqliteToo) {
    testing::TempDir dir;
    ConnectionPool pool(dir.file("x.db"), 2);
    auto connection = pool.acquire(1s);
    EXPECT_EQ(connection->dialect(), Dialect::sqlite);
    connection->exec("CREATE TABLE t (v INTEGER)");
}

// Stops and starts the test's own server, so these share one for speed.
class RestartTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { server_ = new testing::OwnPostgresServer(); }
    static void TearDownTestSuite() {
        delete server_;
        server_ = nullptr;
    }
    static testing::OwnPostgresServer* server_;
};
testing::OwnPostgresServer* RestartTest::server_ = nullptr;

TEST_F(RestartTest, AConnectionReopensAfterTheServerRestarts) {
    Connection connection(server_->url());
    connection.exec("CREATE TABLE IF NOT EXISTS t (v BIGINT)");
    server_->halt();
    try {
        Statement(connection, "INSERT INTO t VALUES (1)").run();
        FAIL() << "wrote to a stopped server";
    } catch (const Error& e) {
        EXPECT_TRUE(e.is_storage_unavailable()) << e.what();
    }
    EXPECT_TRUE(connection.needs_reopen());
    try {
        connection.reopen();
        FAIL() << "reconnected to a stopped server";
    } catch (const Error& e) {
        EXPECT_TRUE(e.is_storage_unavailable()) << e.what();
    }
    server_->restart();
    connection.reopen();
    EXPECT_FALSE(connection.needs_reopen());
    Statement(connection, "INSERT INTO t VALUES (1)").run();
    EXPECT_EQ(connection.changes(), 1);
}

TEST_F(RestartTest, AnIdleConnectionKnowsItsServerRestartedBeforeItsNextStatement) {
    Connection connection(server_->url());
    Statement(connection, "SELECT 1").run();
    server_->restart();
    // The server's farewell reaches the socket soon after it goes; no statement needed.
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (!connection.needs_reopen() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    EXPECT_TRUE(connection.needs_reopen());
}

TEST_F(RestartTest, ThePoolHandsOutAReconnectedConnectionAfterARestart) {
    ConnectionPool pool(server_->url(), 2);
    std::int64_t before = 0;
    {
        auto connection = pool.acquire(1s);
        before = backend_pid(*connection);
    }
    server_->restart();
    // restart() returns once the old server's processes are gone, their sockets closed.
    auto connection = pool.acquire(1s);
    EXPECT_NE(backend_pid(*connection), before);
    EXPECT_EQ(pool.open_connections(), 1);
}

TEST_F(RestartTest, ListensAgainAfterAReopen) {
    Connection listener(server_->url());
    listener.listen("lookout_jobs");
    server_->restart();
    while (!listener.needs_reopen()) std::this_thread::sleep_for(10ms);
    listener.reopen();
    Connection sender(server_->url());
    sender.exec("NOTIFY lookout_jobs, 'after'");
    const auto notification = listener.wait_for_notification(5s);
    ASSERT_TRUE(notification.has_value());
    EXPECT_EQ(notification->payload, "after");
}

TEST(Notifications, DeliveredOnCommitOnly) {
    testing::PostgresDatabase database;
    Connection listener(database.url());
    Connection sender(database.url());
    listener.listen("lookout_jobs");
    listener.listen("lookout_cancel");
    {
        Transaction transaction(sender);
        sender.exec("NOTIFY lookout_jobs, 'rolled back'");
    }
    EXPECT_EQ(listener.wait_for_notification(200ms), std::nullopt);
    {
        Transaction transaction(sender);
        Statement(sender, "SELECT pg_notify(?, ?)").bind(1, "lookout_cancel").bind(2, "17").run();
        EXPECT_EQ(listener.wait_for_notification(100ms), std::nullopt) << "delivered before the commit";
        transaction.commit();
    }
    const auto start = std::chrono::steady_clock::now();
    const auto notification = listener.wait_for_notification(5s);
    ASSERT_TRUE(notification.has_value());
    EXPECT_EQ(notification->channel, "lookout_cancel");
    EXPECT_EQ(notification->payload, "17");
    EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
    EXPECT_EQ(listener.wait_for_notification(0ms), std::nullopt);
}

TEST(Notifications, ReceivedDuringOtherStatementsAreKept) {
    testing::PostgresDatabase database;
    Connection listener(database.url());
    Connection sender(database.url());
    listener.listen("lookout_jobs");
    sender.exec("NOTIFY lookout_jobs");
    // Whether it arrives while these run or after, it is not lost.
    for (int i = 0; i < 20; ++i) Statement(listener, "SELECT 1").run();
    const auto notification = listener.wait_for_notification(5s);
    ASSERT_TRUE(notification.has_value());
    EXPECT_EQ(notification->channel, "lookout_jobs");
    EXPECT_EQ(notification->payload, "");
}

TEST(Notifications, SqliteWaitsTheTimeoutAndReturnsNothing) {
    testing::TempDir dir;
    Connection connection(dir.file("x.db"));
    connection.listen("lookout_jobs");
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(connection.wait_for_notification(50ms), std::nullopt);
    EXPECT_GE(std::chrono::steady_clock::now() - start, 50ms);
}

}  // namespace
}  // namespace lookout::db
