#include "db/job_store.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "db/migrations.h"
#include "tests/support/temp_dir.h"

namespace lookout::db {
namespace {

int count_rows(Connection& connection, const char* table) {
    Statement query(connection, std::string("SELECT count(*) FROM ") + table);
    query.step();
    return query.column_int(0);
}

JobFilter filter(std::optional<ForestId> forest_id,
                 std::optional<JobStatus> status = std::nullopt,
                 int limit = 50,
                 std::optional<std::int64_t> cursor = std::nullopt) {
    JobFilter result;
    result.forest_id = forest_id;
    result.status = status;
    result.limit = limit;
    result.cursor = cursor;
    return result;
}

class JobStoreTest : public ::testing::Test {
  protected:
    testing::TempDir dir_;
    Connection connection_{dir_.file("lookout.db")};
    JobStore jobs_{connection_};
    ForestId forest_{};

    void SetUp() override {
        migrate(connection_);
        solver::Forest forest;
        forest.name = "f";
        forest.points = {{"H1", solver::Level::high, {1, 1}}, {"L1", solver::Level::low, {2, 2}}};
        forest_ = ForestStore(connection_).create(forest);
    }

    NewJob new_job(std::optional<std::string> key = std::nullopt, std::uint64_t seed = 7) const {
        return {.forest_id = forest_,
                .algorithm = "memetic",
                .options_json = R"({"generations":10})",
                .seed = seed,
                .forest_json = R"({"name":"f"})",
                .idempotency_key = std::move(key),
                .generations = 10};
    }
};

TEST_F(JobStoreTest, CreateStoresAQueuedJobWithItsSnapshot) {
    const auto created = jobs_.create(new_job());
    EXPECT_TRUE(created.created);
    const auto job = jobs_.get(created.id);
    EXPECT_EQ(job.status, JobStatus::queued);
    EXPECT_EQ(job.seed, 7u);
    EXPECT_EQ(job.forest_json, R"({"name":"f"})");
    EXPECT_EQ(job.progress.generations, 10);
    EXPECT_FALSE(job.started_at);
    EXPECT_EQ(jobs_.count_queued(), 1);
}

TEST_F(JobStoreTest, LargeSeedsRoundTrip) {
    const std::uint64_t seed = 18446744073709551615ull;
    const auto created = jobs_.create(new_job(std::nullopt, seed));
    EXPECT_EQ(jobs_.get(created.id).seed, seed);
}

TEST_F(JobStoreTest, SameIdempotencyKeyReturnsTheSameJob) {
    const auto first = jobs_.create(new_job("abc"));
    const auto second = jobs_.create(new_job("abc"));
    EXPECT_EQ(first.id, second.id);
    EXPECT_FALSE(second.created);
    EXPECT_EQ(count_rows(connection_, "plans"), 1);
    EXPECT_THROW(jobs_.create(new_job("abc", 8)), Conflict);
    EXPECT_TRUE(jobs_.create(new_job("other")).created);
}

TEST_F(JobStoreTest, ClaimTakesTheOldestAndCountsTheAttempt) {
    const auto a = jobs_.create(new_job()).id;
    const auto b = jobs_.create(new_job()).id;
    const auto claimed = jobs_.claim_next("me", 1000);
    ASSERT_TRUE(claimed);
    EXPECT_EQ(claimed->id, a);
    EXPECT_EQ(claimed->status, JobStatus::running);
    EXPECT_EQ(claimed->attempts, 1);
    EXPECT_TRUE(claimed->started_at);
    EXPECT_EQ(jobs_.claim_next("me", 1000)->id, b);
    EXPECT_FALSE(jobs_.claim_next("me", 1000));
}

TEST_F(JobStoreTest, ClaimIsExclusiveAcrossConnections) {
    constexpr int kJobs = 60;
    for (int i = 0; i < kJobs; ++i) jobs_.create(new_job());
    std::mutex mutex;
    std::multiset<std::int64_t> claimed;
    auto worker = [&] {
        Connection own(dir_.file("lookout.db"));
        JobStore store(own);
        while (auto job = store.claim_next("w", 1000)) {
            std::lock_guard lock(mutex);
            claimed.insert(raw(job->id));
        }
    };
    std::thread one(worker), two(worker), three(worker);
    one.join();
    two.join();
    three.join();
    EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs));
    EXPECT_EQ(std::set<std::int64_t>(claimed.begin(), claimed.end()).size(), static_cast<std::size_t>(kJobs));
}

TEST_F(JobStoreTest, FinishStoresResultAndConvergenceTogether) {
    const auto id = jobs_.create(new_job()).id;
    ASSERT_TRUE(jobs_.claim_next("me", 1000));
    jobs_.record_progress(
        id, {.generation = 3, .generations = 10, .best_km = 12.5, .percent = 30, .lower_bound_km = 9.5}, 2000);
    EXPECT_EQ(jobs_.get(id).progress.generation, 3);
    EXPECT_EQ(jobs_.get(id).progress.lower_bound_km, 9.5);
    JobOutcome outcome;
    outcome.result_json = R"({"total_km":10})";
    outcome.best_km_per_generation = {12.5, 11.0, 10.0};
    outcome.progress = {.generation = 3, .generations = 10, .best_km = 10.0, .percent = 100, .lower_bound_km = 10.0};
    EXPECT_TRUE(jobs_.finish(id, outcome));
    const auto job = jobs_.get(id);
    EXPECT_EQ(job.status, JobStatus::succeeded);
    EXPECT_EQ(job.result_json, R"({"total_km":10})");
    EXPECT_TRUE(job.finished_at);
    EXPECT_EQ(job.progress.lower_bound_km, 10.0);
    EXPECT_EQ(jobs_.convergence(id), (std::vector<double>{12.5, 11.0, 10.0}));
    EXPECT_FALSE(jobs_.finish(id, outcome));  // no longer running
}

TEST_F(JobStoreTest, FailedFinishLeavesNoRows) {
    const auto id = jobs_.create(new_job()).id;
    ASSERT_TRUE(jobs_.claim_next("me", 1000));
    JobOutcome outcome;
    outcome.result_json = "{}";
    outcome.best_km_per_generation = {3.0, 2.0};
    // The second convergence row fails after the job row and the first one were written.
    connection_.exec("CREATE TRIGGER refuse_second BEFORE INSERT ON convergence WHEN NEW.generation = 2 "
                     "BEGIN SELECT RAISE(ABORT, 'refused'); END");
    EXPECT_THROW(jobs_.finish(id, outcome), Error);
    EXPECT_EQ(jobs_.get(id).status, JobStatus::running);
    EXPECT_FALSE(jobs_.get(id).result_json);
    EXPECT_EQ(count_rows(connection_, "convergence"), 0);
}

TEST_F(JobStoreTest, CancelQueuedRunningAndFinished) {
    const auto queued = jobs_.create(new_job()).id;
    EXPECT_EQ(jobs_.cancel(queued), CancelResult::cancelled);
    EXPECT_EQ(jobs_.get(queued).status, JobStatus::cancelled);
    EXPECT_FALSE(jobs_.claim_next("me", 1000));  // a cancelled job never runs

    const auto running = jobs_.create(new_job()).id;
    ASSERT_TRUE(jobs_.claim_next("me", 1000));
    EXPECT_EQ(jobs_.cancel(running), CancelResult::stopping);
    EXPECT_TRUE(jobs_.get(running).cancel_requested);
    EXPECT_EQ(jobs_.cancel(queued), CancelResult::finished);
    EXPECT_THROW(jobs_.cancel(JobId{999}), NotFound);
}

TEST_F(JobStoreTest, RequeueRunningAtStartup) {
    const auto a = jobs_.create(new_job()).id;
    const auto b = jobs_.create(new_job()).id;
    const auto c = jobs_.create(new_job()).id;
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(jobs_.claim_next("dead", 1000));
    jobs_.cancel(c);
    // b has used up its attempts.
    Statement(connection_, "UPDATE plans SET attempts = 3 WHERE id = ?").bind(1, raw(b)).run();
    const auto counts = jobs_.requeue_running(3);
    EXPECT_EQ(counts.requeued, 1);
    EXPECT_EQ(counts.failed, 1);
    EXPECT_EQ(counts.cancelled, 1);
    EXPECT_EQ(jobs_.get(a).status, JobStatus::queued);
    EXPECT_EQ(jobs_.get(a).seed, 7u);
    EXPECT_EQ(jobs_.get(b).status, JobStatus::failed);
    EXPECT_TRUE(jobs_.get(b).error);
    EXPECT_EQ(jobs_.get(c).status, JobStatus::cancelled);
    EXPECT_EQ(jobs_.claim_next("new", 1000)->attempts, 2);
}

TEST_F(JobStoreTest, RequeueSparesLiveLeases) {
    const auto id = jobs_.create(new_job()).id;
    ASSERT_TRUE(jobs_.claim_next("alive", 5000));
    EXPECT_EQ(jobs_.requeue_running(3, 4000).requeued, 0);
    EXPECT_EQ(jobs_.requeue_running(3, 6000).requeued, 1);
    EXPECT_EQ(jobs_.get(id).status, JobStatus::queued);
}

TEST_F(JobStoreTest, ReleaseDoesNotCountTheAttempt) {
    const auto id = jobs_.create(new_job()).id;
    ASSERT_TRUE(jobs_.claim_next("me", 1000));
    jobs_.release(id);
    EXPECT_EQ(jobs_.get(id).status, JobStatus::queued);
    EXPECT_EQ(jobs_.get(id).attempts, 0);
}

TEST_F(JobStoreTest, ListFiltersAndPages) {
    solver::Forest other;
    other.name = "g";
    const auto second_forest = ForestStore(connection_).create(other);
    for (int i = 0; i < 3; ++i) jobs_.create(new_job());
    auto job = new_job();
    job.forest_id = second_forest;
    jobs_.create(job);
    jobs_.claim_next("me", 1000);

    EXPECT_EQ(jobs_.list({}).items.size(), 4u);
    EXPECT_EQ(jobs_.list(filter(second_forest)).items.size(), 1u);
    EXPECT_EQ(jobs_.list(filter(std::nullopt, JobStatus::running)).items.size(), 1u);
    EXPECT_EQ(jobs_.list(filter(forest_, JobStatus::queued)).items.size(), 2u);
    const auto page = jobs_.list(filter(std::nullopt, std::nullopt, 3));
    ASSERT_EQ(page.items.size(), 3u);
    ASSERT_TRUE(page.next_cursor);
    EXPECT_EQ(jobs_.list(filter(std::nullopt, std::nullopt, 3, page.next_cursor)).items.size(), 1u);
    EXPECT_TRUE(page.items[0].forest_json.empty());  // list leaves the heavy text out
}

TEST(JobStatusNames, RoundTrip) {
    for (auto status : {JobStatus::queued, JobStatus::running, JobStatus::succeeded, JobStatus::failed,
                        JobStatus::cancelled})
        EXPECT_EQ(parse_job_status(to_string(status)), status);
    EXPECT_FALSE(parse_job_status("done"));
}

}  // namespace
}  // namespace lookout::db
