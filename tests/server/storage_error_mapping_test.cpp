// Storage failures are the operator's to fix and the client's to retry: a full disk is
// 507 "storage full", a database that cannot be written 503, both with Retry-After;
// other database failures stay a generic 500.

#include <gtest/gtest.h>

#include <cerrno>

#include "db/connection.h"
#include "server/http/error_mapping.h"

namespace lookout::server {
namespace {

constexpr int kFull = 13, kIoErr = 10, kReadOnly = 8, kCorrupt = 11;  // SQLite result codes

std::string header(const MappedError& mapped, const std::string& name) {
    for (const auto& [key, value] : mapped.headers)
        if (key == name) return value;
    return {};
}

TEST(StorageErrorMapping, FullDiskIs507WithRetryAfter) {
    bool internal = true;
    const auto mapped = map_exception(std::make_exception_ptr(db::Error("disk full", kFull, kFull)), &internal);
    EXPECT_EQ(mapped.problem.status, 507);
    EXPECT_NE(mapped.problem.detail.find("storage full"), std::string::npos);
    EXPECT_FALSE(header(mapped, "Retry-After").empty());
    EXPECT_FALSE(internal);
    // ENOSPC behind an I/O error is a full disk too.
    const auto io = map_exception(std::make_exception_ptr(db::Error("write", kIoErr, 778, ENOSPC)));
    EXPECT_EQ(io.problem.status, 507);
}

TEST(StorageErrorMapping, ReadOnlyIs503WithRetryAfter) {
    const auto mapped = map_exception(std::make_exception_ptr(db::Error("readonly", kReadOnly, kReadOnly)));
    EXPECT_EQ(mapped.problem.status, 503);
    EXPECT_NE(mapped.problem.detail.find("storage unavailable"), std::string::npos);
    EXPECT_FALSE(header(mapped, "Retry-After").empty());
}

TEST(StorageErrorMapping, OtherDatabaseFailuresStayA500) {
    bool internal = false;
    const auto mapped = map_exception(std::make_exception_ptr(db::Error("corrupt", kCorrupt, kCorrupt)), &internal);
    EXPECT_EQ(mapped.problem.status, 500);
    EXPECT_TRUE(internal);
    EXPECT_TRUE(header(mapped, "Retry-After").empty());
}

}  // namespace
}  // namespace lookout::server
