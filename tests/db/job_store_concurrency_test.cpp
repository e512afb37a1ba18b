// The job store under several connections at once, as replicas (or handler threads) use
// it: idempotency keys, snapshots and claims stay right when requests race, and on
// PostgreSQL claims skip each other's locked rows and notifications follow commits.

#include <gtest/gtest.h>

#include <atomic>
#include <barrier>
#include <mutex>
#include <set>
#include <thread>

#include "db/job_store.h"
#include "tests/db/store_fixture.h"

namespace lookout::db {
namespace {

using std::chrono::milliseconds;
constexpr milliseconds kLease{30000};

class JobStoreRaceTest : public StoreTest {
  protected:
    ForestId forest_{};

    void SetUp() override {
        solver::Forest forest;
        forest.name = "f";
        forest.points = {{"H1", solver::Level::high, {1, 1}}};
        forest_ = ForestStore(connection()).create(forest);
    }

    NewJob new_job(std::optional<std::string> key = std::nullopt) const {
        return {.forest_id = forest_,
                .algorithm = "memetic",
                .options_json = "{}",
                .seed = 3,
                .forest_json = R"({"name":"f"})",
                .idempotency_key = std::move(key),
                .generations = 10};
    }

    // Runs body(i, connection) on n threads with their own connections, all started
    // together once every connection is open.
    template <class Body>
    void on_threads(int n, Body body) {
        std::barrier start(n);
        std::vector<std::thread> threads;
        for (int i = 0; i < n; ++i)
            threads.emplace_back([&, i] {
                const auto own = open();
                start.arrive_and_wait();
                body(i, *own);
            });
        for (auto& thread : threads) thread.join();
    }
};

TEST_P(JobStoreRaceTest, OneIdempotencyKeyFromManyConnectionsAtOnceMakesOnePlan) {
    constexpr int kThreads = 8;
    std::mutex mutex;
    std::set<std::int64_t> ids;
    std::atomic<int> created{0}, errors{0};
    on_threads(kThreads, [&](int, Connection& own) {
        try {
            const auto result = JobStore(own).create(new_job("same-key"));
            if (result.created) ++created;
            std::lock_guard lock(mutex);
            ids.insert(raw(result.id));
        } catch (const std::exception& e) {
            ++errors;
            ADD_FAILURE() << e.what();
        }
    });
    EXPECT_EQ(errors, 0);
    EXPECT_EQ(created, 1);
    EXPECT_EQ(ids.size(), 1u);
    EXPECT_EQ(count_rows("plans"), 1);
    EXPECT_EQ(count_rows("forest_snapshots"), 1);
}

TEST_P(JobStoreRaceTest, TheSameContentFromManyConnectionsSharesOneSnapshot) {
    constexpr int kThreads = 6;
    std::atomic<int> created{0};
    on_threads(kThreads, [&](int i, Connection& own) {
        if (JobStore(own).create(new_job("key-" + std::to_string(i))).created) ++created;
    });
    EXPECT_EQ(created, kThreads);
    EXPECT_EQ(count_rows("plans"), kThreads);
    EXPECT_EQ(count_rows("forest_snapshots"), 1);
}

TEST_P(JobStoreRaceTest, ClaimersRacingOverFewJobsTakeEachOnce) {
    constexpr int kJobs = 5, kThreads = 6;
    for (int i = 0; i < kJobs; ++i) JobStore(connection()).create(new_job());
    std::mutex mutex;
    std::multiset<std::int64_t> claimed;
    on_threads(kThreads, [&](int i, Connection& own) {
        JobStore store(own);
        while (auto job = store.claim_next("replica" + std::to_string(i), kLease)) {
            std::lock_guard lock(mutex);
            claimed.insert(raw(job->id));
        }
    });
    EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs));
    EXPECT_EQ(std::set<std::int64_t>(claimed.begin(), claimed.end()).size(), static_cast<std::size_t>(kJobs));
}

TEST_P(JobStoreRaceTest, OnePointNameFromManyConnectionsAtOnceIsStoredOnce) {
    constexpr int kThreads = 6;
    std::atomic<int> added{0}, duplicates{0};
    on_threads(kThreads, [&](int, Connection& own) {
        try {
            ForestStore(own).add_point(forest_, {"L7", solver::Level::low, {7, 7}});
            ++added;
        } catch (const DuplicateName& duplicate) {
            if (duplicate.kind() == DuplicateName::Kind::point && duplicate.name() == "L7") ++duplicates;
        }
    });
    EXPECT_EQ(added, 1);
    EXPECT_EQ(duplicates, kThreads - 1);
    EXPECT_EQ(count_rows("points"), 2);
}

LOOKOUT_STORE_TEST_ON_EVERY_BACKEND(JobStoreRaceTest);

// What only PostgreSQL has: row locks that claims skip, and LISTEN/NOTIFY.
class JobStorePostgresTest : public JobStoreRaceTest {
  protected:
    // True once some other session of this database waits for a lock.
    bool someone_waits_for_a_lock() {
        Statement query(connection(),
                        "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() "
                        "AND wait_event_type = 'Lock'");
        query.step();
        return query.column_int(0) > 0;
    }

    void wait_until_someone_waits_for_a_lock() {
        for (int i = 0; i < 1000 && !someone_waits_for_a_lock(); ++i)
            std::this_thread::sleep_for(milliseconds(5));
        ASSERT_TRUE(someone_waits_for_a_lock()) << "the other connection never blocked";
    }
};

TEST_P(JobStorePostgresTest, AClaimSkipsTheRowAnotherClaimHoldsInsteadOfWaiting) {
    const auto first = JobStore(connection()).create(new_job()).id;
    const auto second = JobStore(connection()).create(new_job()).id;
    const auto a = open();
    const auto b = open();
    // a's claim stays uncommitted: its row lock lives until the commit.
    Transaction held(*a);
    const auto a_job = JobStore(*a).claim_next("a", kLease);
    ASSERT_TRUE(a_job);
    EXPECT_EQ(a_job->id, first);
    // b neither waits for a's lock nor takes a's job: it gets the next one at once.
    const auto started = std::chrono::steady_clock::now();
    const auto b_job = JobStore(*b).claim_next("b", kLease);
    EXPECT_LT(std::chrono::steady_clock::now() - started, milliseconds(2000));
    ASSERT_TRUE(b_job);
    EXPECT_EQ(b_job->id, second);
    EXPECT_FALSE(JobStore(*b).claim_next("b", kLease));
    held.commit();
    EXPECT_EQ(JobStore(connection()).get(first).attempts, 1);
    EXPECT_EQ(JobStore(connection()).get(second).attempts, 1);
}

TEST_P(JobStorePostgresTest, ASweepSkipsAJobItsWorkerIsWritingInsteadOfWaiting) {
    JobStore jobs(connection());
    const auto id = jobs.create(new_job()).id;
    const auto worker = open();
    ASSERT_TRUE(JobStore(*worker).claim_next("slow", kLease));
    Statement(connection(), "UPDATE plans SET lease_until_ms = lease_until_ms - 60000 WHERE id = ?")
        .bind(1, raw(id))
        .run();
    // The worker stores its result just as its lease runs out; its commit is pending.
    Transaction storing(*worker);
    JobOutcome outcome;
    outcome.result_json = "{}";
    ASSERT_TRUE(JobStore(*worker).finish(id, "slow", outcome));
    const auto started = std::chrono::steady_clock::now();
    const auto counts = jobs.requeue_expired(3);  // would wait out lock_timeout without SKIP LOCKED
    EXPECT_LT(std::chrono::steady_clock::now() - started, milliseconds(2000));
    EXPECT_EQ(counts.requeued + counts.failed + counts.cancelled, 0);
    storing.commit();
    EXPECT_EQ(jobs.get(id).status, JobStatus::succeeded);
    EXPECT_EQ(jobs.get(id).attempts, 1);
}

TEST_P(JobStorePostgresTest, APlanAskedWhileItsForestIsBeingDeletedWaitsAndFindsNoForest) {
    const auto deleter = open();
    Transaction deleting(*deleter);
    ForestStore(*deleter).lock(forest_);
    std::atomic<bool> not_found{false};
    std::thread asker([&] {
        const auto own = open();
        try {
            JobStore(*own).create(new_job());
        } catch (const NotFound&) {
            not_found = true;
        }
    });
    wait_until_someone_waits_for_a_lock();
    ForestStore(*deleter).remove(forest_);
    deleting.commit();
    asker.join();
    EXPECT_TRUE(not_found);
    EXPECT_EQ(count_rows("plans"), 0);
}

TEST_P(JobStorePostgresTest, AKeyInsertedByAWriterOutsideTheStoreStillMakesOnePlan) {
    // The other writer's uncommitted row (its foreign key share-locks the forest row)
    // makes create() wait at the forest lock; after the commit it answers with that row
    // (ON CONFLICT DO NOTHING guards the same, should a writer ever get past the lock).
    const auto other = open();
    Transaction inserting(*other);
    Statement insert(*other,
                     "INSERT INTO plans (forest_id, status, algorithm, options_json, seed, idempotency_key, "
                     "generations, created_at) VALUES (?, 'queued', 'memetic', '{}', 3, 'raced', 10, 'then') "
                     "RETURNING id");
    insert.bind(1, raw(forest_));
    ASSERT_TRUE(insert.step());
    const JobId theirs{insert.column_int64(0)};
    insert.reset();
    std::optional<CreatedJob> ours;
    std::thread asker([&] {
        const auto own = open();
        ours = JobStore(*own).create(new_job("raced"));
    });
    wait_until_someone_waits_for_a_lock();
    inserting.commit();
    asker.join();
    ASSERT_TRUE(ours);
    EXPECT_EQ(ours->id, theirs);
    EXPECT_FALSE(ours->created);
    EXPECT_EQ(count_rows("plans"), 1);
    EXPECT_EQ(count_rows("forest_snapshots"), 0);  // the loser's snapshot was rolled back
}

TEST_P(JobStorePostgresTest, ANotificationOfANewJobArrivesOnlyAfterTheCommit) {
    const auto listener = open();
    listener->listen(kJobsChannel);
    JobStore jobs(connection());
    {
        Transaction transaction(connection());
        jobs.create(new_job());
        EXPECT_FALSE(listener->wait_for_notification(milliseconds(200)));  // not committed yet
        transaction.commit();
    }
    const auto notification = listener->wait_for_notification(milliseconds(5000));
    ASSERT_TRUE(notification);
    EXPECT_EQ(notification->channel, kJobsChannel);
    {
        // Rolled back: nobody hears of it.
        Transaction transaction(connection());
        jobs.create(new_job());
    }
    EXPECT_FALSE(listener->wait_for_notification(milliseconds(200)));
}

TEST_P(JobStorePostgresTest, ReleaseAndRequeueWakeWorkersAndACancelNamesItsJob) {
    const auto listener = open();
    listener->listen(kJobsChannel);
    listener->listen(kCancelChannel);
    JobStore jobs(connection());
    const auto id = jobs.create(new_job()).id;
    ASSERT_EQ(listener->wait_for_notification(milliseconds(5000))->channel, kJobsChannel);

    ASSERT_TRUE(jobs.claim_next("me", kLease));
    ASSERT_TRUE(jobs.release(id, "me"));
    ASSERT_EQ(listener->wait_for_notification(milliseconds(5000))->channel, kJobsChannel);

    ASSERT_TRUE(jobs.claim_next("me", kLease));
    ASSERT_EQ(jobs.requeue_running(3).requeued, 1);
    ASSERT_EQ(listener->wait_for_notification(milliseconds(5000))->channel, kJobsChannel);

    ASSERT_TRUE(jobs.claim_next("me", kLease));
    ASSERT_EQ(jobs.cancel(id), CancelResult::stopping);
    const auto cancel = listener->wait_for_notification(milliseconds(5000));
    ASSERT_TRUE(cancel);
    EXPECT_EQ(cancel->channel, kCancelChannel);
    EXPECT_EQ(cancel->payload, std::to_string(raw(id)));
    EXPECT_FALSE(listener->wait_for_notification(milliseconds(100)));  // nothing else was sent
}

INSTANTIATE_TEST_SUITE_P(Backends, JobStorePostgresTest, ::testing::Values(Backend::postgresql), backend_test_name);

}  // namespace
}  // namespace lookout::db
