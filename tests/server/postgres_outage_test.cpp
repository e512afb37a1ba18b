// PostgreSQL stopped under a running replica and started again: requests get 503 with
// Retry-After at once (no hang, no crash), a plan that finished solving meanwhile is
// stored once the database is back (not failed, not lost), and the replica recovers by
// itself. The test runs a PostgreSQL server of its own, as it stops it.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/db/own_postgres_server.h"
#include "tests/support/test_server.h"

namespace lookout::testing {
namespace {

using Clock = std::chrono::steady_clock;


// Polls until `ready` holds for the answer of GET path, or the timeout passes.
template <class Ready>
httplib::Result wait_for(httplib::Client& client, const std::string& path, Ready ready,
                         std::chrono::seconds timeout = std::chrono::seconds(30)) {
    const auto deadline = Clock::now() + timeout;
    httplib::Result result = client.Get(path);
    while (!(result && ready(*result)) && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        result = client.Get(path);
    }
    return result;
}

TEST(PostgresOutage, AnswersAre503MeanwhileAndNothingAcceptedIsLost) {
    LOOKOUT_POSTGRES_ONLY("it stops a PostgreSQL server of its own");
    OwnPostgresServer postgres;
    server::Config config = test_config(postgres.url());
    config.workers = 1;
    TestServer server(config);
    auto client = server.client();
    const auto forest = create_forest(*client, read_text(source_dir() / "bench" / "instances" / "case3-s01.json"));
    // About two seconds of solving: it ends while the database is away.
    const auto plan = submit_plan(*client, forest, {{"algorithm", "ga"}, {"generations", 100000}, {"time_limit_s", 2}});
    const auto running = wait_for(*client, plan_url(plan), [](const httplib::Response& answer) {
        return answer.status == 200 && json::parse(answer.body, nullptr, false).value("status", "") == "running";
    });
    ASSERT_TRUE(running);

    postgres.halt();
    const auto asked = Clock::now();
    const auto health = client->Get("/v1/health");
    ASSERT_TRUE(health) << "no answer while the database is away";
    EXPECT_EQ(health->status, 503) << health->body;
    EXPECT_FALSE(health->get_header_value("Retry-After").empty());
    EXPECT_EQ(health->get_header_value("Content-Type"), "application/problem+json");
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - asked).count(), 10.0);
    const auto write = client->Post("/v1/forests", read_text(source_dir() / "bench" / "instances" / "case1-s01.json"),
                                    "application/json");
    ASSERT_TRUE(write);
    EXPECT_EQ(write->status, 503) << write->body;
    // The solve ends meanwhile; its result waits for the database.
    std::this_thread::sleep_for(std::chrono::seconds(3));

    postgres.restart();
    const auto back = wait_for(*client, "/v1/health", [](const httplib::Response& answer) { return answer.status == 200; });
    ASSERT_TRUE(back);
    EXPECT_EQ(back->status, 200) << back->body;
    const auto done = wait_for_plan(*client, plan, std::chrono::seconds(30));
    EXPECT_EQ(done["status"], "succeeded") << done.dump();
    EXPECT_EQ(done["attempts"], 1) << done.dump();
    EXPECT_TRUE(done["result"].is_object());
    // And the replica works as before: a new plan is claimed and solved.
    const auto next = submit_plan(*client, forest, {{"algorithm", "ga"}, {"generations", 5}});
    EXPECT_EQ(wait_for_plan(*client, next, std::chrono::seconds(30))["status"], "succeeded");
}

}  // namespace
}  // namespace lookout::testing
