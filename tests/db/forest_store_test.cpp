#include "db/forest_store.h"

#include <gtest/gtest.h>

#include "db/job_store.h"
#include "db/migrations.h"
#include "tests/support/temp_dir.h"

namespace lookout::db {
namespace {

solver::Forest small_forest() {
    solver::Forest forest;
    forest.name = "small";
    forest.crs = solver::Crs::planar;
    forest.bases.front().at = {0, 0};
    forest.rounds = 2;
    forest.uav.max_leg_km = 100;
    forest.points = {{"H1", solver::Level::high, {1, 2}},
                     {"L1", solver::Level::low, {3, 4}},
                     {"L2", solver::Level::low, {5, 6}}};
    return forest;
}

int count_rows(Connection& connection, const char* table) {
    Statement query(connection, std::string("SELECT count(*) FROM ") + table);
    query.step();
    return query.column_int(0);
}

class ForestStoreTest : public ::testing::Test {
  protected:
    testing::TempDir dir_;
    Connection connection_{dir_.file("lookout.db")};
    ForestStore store_{connection_};
    void SetUp() override { migrate(connection_); }
};

TEST_F(ForestStoreTest, CreateThenGetRoundTrips) {
    const auto forest = small_forest();
    const auto id = store_.create(forest);
    const auto stored = store_.get(id);
    EXPECT_EQ(stored.forest, forest);
    EXPECT_EQ(stored.point_ids.size(), 3u);
    EXPECT_EQ(stored.created_at.size(), 24u);  // 2024-01-01T00:00:00.000Z
    EXPECT_EQ(stored.created_at.back(), 'Z');
}

TEST_F(ForestStoreTest, DuplicatePointNameWritesNothing) {
    auto forest = small_forest();
    forest.points.push_back({"L1", solver::Level::low, {7, 8}});
    try {
        store_.create(forest);
        FAIL() << "expected Conflict";
    } catch (const Conflict& conflict) {
        EXPECT_EQ(conflict.pointer(), "/points/3/name");
    }
    EXPECT_EQ(count_rows(connection_, "forests"), 0);
    EXPECT_EQ(count_rows(connection_, "points"), 0);
}

TEST_F(ForestStoreTest, UnknownIdsThrowNotFound) {
    EXPECT_THROW(store_.get(ForestId{42}), NotFound);
    EXPECT_THROW(store_.patch(ForestId{42}, {.name = "x", .rounds = {}, .uav = {}, .round_minutes = {}}), NotFound);
    EXPECT_THROW(store_.remove(ForestId{42}), NotFound);
    EXPECT_THROW(store_.list_points(ForestId{42}), NotFound);
    const auto id = store_.create(small_forest());
    EXPECT_THROW(store_.get_point(id, PointId{999}), NotFound);
    EXPECT_THROW(store_.remove_point(id, PointId{999}), NotFound);
}

TEST_F(ForestStoreTest, ListPagesWithACursor) {
    for (int i = 0; i < 5; ++i) store_.create(small_forest());
    auto first = store_.list(2, std::nullopt);
    ASSERT_EQ(first.items.size(), 2u);
    ASSERT_TRUE(first.next_cursor);
    EXPECT_EQ(first.items[0].point_count, 3);
    auto second = store_.list(2, first.next_cursor);
    auto third = store_.list(2, second.next_cursor);
    EXPECT_EQ(second.items.size(), 2u);
    EXPECT_EQ(third.items.size(), 1u);
    EXPECT_FALSE(third.next_cursor);
    EXPECT_LT(raw(first.items[1].id), raw(second.items[0].id));
}

TEST_F(ForestStoreTest, PatchChangesOnlyGivenFields) {
    const auto id = store_.create(small_forest());
    store_.patch(id, {.name = "renamed", .rounds = std::nullopt, .uav = std::nullopt, .round_minutes = {}});
    auto stored = store_.get(id);
    EXPECT_EQ(stored.forest.name, "renamed");
    EXPECT_EQ(stored.forest.rounds, 2);
    EXPECT_EQ(stored.forest.uav.max_leg_km, 100);
    store_.patch(id, {.name = std::nullopt, .rounds = 3, .uav = solver::UavLimits{}, .round_minutes = {}});
    stored = store_.get(id);
    EXPECT_EQ(stored.forest.rounds, 3);
    EXPECT_FALSE(stored.forest.uav.max_leg_km);
}

TEST_F(ForestStoreTest, PatchToInvalidRoundsIsRefusedByTheSchema) {
    const auto id = store_.create(small_forest());
    EXPECT_THROW(store_.patch(id, {.name = {}, .rounds = 0, .uav = {}, .round_minutes = {}}), Error);
    EXPECT_EQ(store_.get(id).forest.rounds, 2);
}

TEST_F(ForestStoreTest, PointCrudAndUniqueNames) {
    const auto id = store_.create(small_forest());
    const auto pid = store_.add_point(id, {"L3", solver::Level::low, {9, 9}});
    EXPECT_EQ(store_.get_point(id, pid).point.name, "L3");
    EXPECT_THROW(store_.add_point(id, {"L3", solver::Level::high, {1, 1}}), Conflict);
    EXPECT_THROW(store_.update_point(id, pid, {"H1", solver::Level::low, {1, 1}}), Conflict);
    store_.update_point(id, pid, {"L3b", solver::Level::high, {2, 2}});
    EXPECT_EQ(store_.get_point(id, pid).point, (solver::Point{"L3b", solver::Level::high, {2, 2}}));
    store_.remove_point(id, pid);
    EXPECT_EQ(store_.list_points(id).size(), 3u);
    // The same name in another forest is fine.
    const auto other = store_.create(small_forest());
    EXPECT_NO_THROW(store_.add_point(other, {"L3", solver::Level::low, {1, 1}}));
}

TEST_F(ForestStoreTest, PointOfAnotherForestIsNotFound) {
    const auto a = store_.create(small_forest());
    const auto b = store_.create(small_forest());
    const auto pid = store_.get(a).point_ids.front();
    EXPECT_THROW(store_.get_point(b, pid), NotFound);
    EXPECT_THROW(store_.remove_point(b, pid), NotFound);
}

TEST_F(ForestStoreTest, DeleteIsAConflictWhileAPlanIsQueued) {
    const auto id = store_.create(small_forest());
    JobStore jobs(connection_);
    const auto job = jobs.create({.forest_id = id,
                                  .algorithm = "memetic",
                                  .options_json = "{}",
                                  .seed = 1,
                                  .forest_json = "{}",
                                  .idempotency_key = {},
                                  .generations = 1});
    EXPECT_THROW(store_.remove(id), Conflict);
    EXPECT_EQ(jobs.cancel(job.id), CancelResult::cancelled);
    store_.remove(id);
    EXPECT_THROW(store_.get(id), NotFound);
    EXPECT_THROW(jobs.get(job.id), NotFound);  // finished plans go with their forest
    EXPECT_EQ(count_rows(connection_, "points"), 0);
}

}  // namespace
}  // namespace lookout::db
