#include "server/http/error_mapping.h"

#include <gtest/gtest.h>

#include "api/mission.h"
#include "db/connection.h"
#include "server/http/errors.h"

namespace lookout::server {
namespace {

MappedError mapped(std::exception_ptr error) {
    bool internal = true;
    MappedError result = map_exception(error, &internal);
    EXPECT_FALSE(internal);
    return result;
}

TEST(ErrorMapping, AMissingSortieOfAMissionIs404WithItsReason) {
    const MappedError error = mapped(std::make_exception_ptr(api::SortieNotFound("the plan has no round 3")));
    EXPECT_EQ(error.problem.status, 404);
    EXPECT_NE(error.problem.detail.find("no round 3"), std::string::npos);
}

TEST(ErrorMapping, TheServersOwnNotFoundIs404) {
    const MappedError error = mapped(std::make_exception_ptr(NotFound("static file 'x.js'")));
    EXPECT_EQ(error.problem.status, 404);
    EXPECT_EQ(error.problem.detail, "static file 'x.js' does not exist");
}

TEST(ErrorMapping, AnUnknownExceptionIsAGeneric500) {
    bool internal = false;
    const MappedError error = map_exception(std::make_exception_ptr(std::out_of_range("secret")), &internal);
    EXPECT_TRUE(internal);
    EXPECT_EQ(error.problem.status, 500);
    EXPECT_EQ(error.problem.detail.find("secret"), std::string::npos);
}

}  // namespace
}  // namespace lookout::server
