#include <gtest/gtest.h>

#include "tests/server/view_test_server.h"
#include "tests/support/test_server.h"

namespace lookout::testing {
namespace {

const httplib::Headers kFromAllowed = {{"Origin", "http://ops.example.test"}};
const httplib::Headers kFromOther = {{"Origin", "http://elsewhere.test"}};

TEST(CorsPolicy, MatchesWholeOriginsOnly) {
    const server::CorsPolicy policy({"http://ops.example.test/", "https://b.test"});
    EXPECT_TRUE(policy.allows("http://ops.example.test"));
    EXPECT_TRUE(policy.allows("https://b.test"));
    EXPECT_FALSE(policy.allows("http://ops.example.test.evil"));
    EXPECT_FALSE(policy.allows("https://ops.example.test"));
    EXPECT_FALSE(policy.allows(""));
    EXPECT_FALSE(server::CorsPolicy().enabled());
    EXPECT_TRUE(server::CorsPolicy({"*"}).allows("http://anything.test"));
}

TEST(Cors, AllowedOriginSeesLocationAndRetryAfter) {
    ViewServer server({"http://ops.example.test"});
    auto client = server.client();
    auto created = client->Post("/v1/forests", kFromAllowed,
                                read_text(source_dir() / "bench" / "instances" / "case1-s01.json"), "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201);
    EXPECT_EQ(created->get_header_value("Access-Control-Allow-Origin"), "http://ops.example.test");
    const std::string exposed = created->get_header_value("Access-Control-Expose-Headers");
    EXPECT_NE(exposed.find("Location"), std::string::npos);
    EXPECT_NE(exposed.find("Retry-After"), std::string::npos);
    EXPECT_EQ(created->get_header_value("Vary"), "Origin");

    const auto id = body_json(created)["id"].get<std::int64_t>();
    auto plan = client->Post("/v1/forests/" + std::to_string(id) + "/plans", kFromAllowed,
                             R"({"generations": 5})", "application/json");
    ASSERT_EQ(plan->status, 202);
    EXPECT_EQ(plan->get_header_value("Access-Control-Allow-Origin"), "http://ops.example.test");
    EXPECT_TRUE(plan->has_header("Location"));
    EXPECT_TRUE(plan->has_header("Retry-After"));
}

TEST(Cors, ErrorsCarryTheHeadersToo) {
    ViewServer server({"http://ops.example.test"});
    auto client = server.client();
    for (const char* path : {"/v1/forests/12345", "/no/such/path"}) {
        auto answer = client->Get(path, kFromAllowed);
        ASSERT_TRUE(answer);
        EXPECT_EQ(answer->status, 404);
        EXPECT_EQ(answer->get_header_value("Access-Control-Allow-Origin"), "http://ops.example.test") << path;
    }
}

TEST(Cors, OtherOriginsGetNoAllowOrigin) {
    ViewServer server({"http://ops.example.test"});
    auto client = server.client();
    auto answer = client->Get("/v1/health", kFromOther);
    ASSERT_EQ(answer->status, 200);
    EXPECT_FALSE(answer->has_header("Access-Control-Allow-Origin"));
    EXPECT_EQ(answer->get_header_value("Vary"), "Origin");
}

TEST(Cors, PreflightIsAnswered) {
    ViewServer server({"http://ops.example.test"});
    auto client = server.client();
    httplib::Headers preflight = kFromAllowed;
    preflight.emplace("Access-Control-Request-Method", "POST");
    preflight.emplace("Access-Control-Request-Headers", "content-type, idempotency-key");
    auto answer = client->Options("/v1/forests/1/plans", preflight);
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, 204);
    EXPECT_EQ(answer->get_header_value("Access-Control-Allow-Origin"), "http://ops.example.test");
    EXPECT_NE(answer->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
    EXPECT_NE(answer->get_header_value("Access-Control-Allow-Methods").find("DELETE"), std::string::npos);
    const std::string headers = answer->get_header_value("Access-Control-Allow-Headers");
    EXPECT_NE(headers.find("Content-Type"), std::string::npos);
    EXPECT_NE(headers.find("Idempotency-Key"), std::string::npos);
    EXPECT_TRUE(answer->has_header("Access-Control-Max-Age"));

    httplib::Headers refused = kFromOther;
    refused.emplace("Access-Control-Request-Method", "DELETE");
    auto denied = client->Options("/v1/forests/1", refused);
    EXPECT_EQ(denied->status, 403);
    EXPECT_EQ(denied->get_header_value("Content-Type"), "application/problem+json");
    EXPECT_FALSE(denied->has_header("Access-Control-Allow-Origin"));
}

TEST(Cors, AnyOriginWithStar) {
    ViewServer server({"*"});
    auto client = server.client();
    auto answer = client->Get("/v1/health", kFromOther);
    EXPECT_EQ(answer->get_header_value("Access-Control-Allow-Origin"), "*");
}

TEST(Cors, NoOriginsConfiguredMeansNoCorsHeaders) {
    ViewServer server;
    auto client = server.client();
    auto answer = client->Get("/v1/health", kFromAllowed);
    EXPECT_FALSE(answer->has_header("Access-Control-Allow-Origin"));
    EXPECT_FALSE(answer->has_header("Vary"));
    httplib::Headers preflight = kFromAllowed;
    preflight.emplace("Access-Control-Request-Method", "POST");
    EXPECT_EQ(client->Options("/v1/forests", preflight)->status, 403);
}

}  // namespace
}  // namespace lookout::testing
