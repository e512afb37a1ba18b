#include "server/config.h"

#include <gtest/gtest.h>

#include <map>

#include "server/cli_args.h"

namespace lookout::server {
namespace {

EnvLookup env_of(std::map<std::string, std::string> values) {
    return [values](const std::string& name) -> std::optional<std::string> {
        const auto it = values.find(name);
        if (it == values.end()) return std::nullopt;
        return it->second;
    };
}

TEST(Config, DefaultsMatchTheIssue) {
    const Config config = parse_config({}, env_of({}));
    EXPECT_EQ(config.host, "127.0.0.1");
    EXPECT_EQ(config.port, 8080);
    EXPECT_EQ(config.db_path, "lookout.db");
    EXPECT_EQ(config.workers, 2);
    EXPECT_EQ(config.max_body_bytes, 8u * 1024 * 1024);
}

TEST(Config, EnvironmentOverridesDefaultsAndArgumentsOverrideBoth) {
    const auto env = env_of({{"LOOKOUT_PORT", "9000"}, {"LOOKOUT_DB", "/data/x.db"}, {"LOOKOUT_WORKERS", "3"},
                             {"LOOKOUT_CORS_ORIGINS", "https://a.example, https://b.example"}});
    const Config from_env = parse_config({}, env);
    EXPECT_EQ(from_env.port, 9000);
    EXPECT_EQ(from_env.db_path, "/data/x.db");
    EXPECT_EQ(from_env.workers, 3);
    EXPECT_EQ(from_env.cors_origins, (std::vector<std::string>{"https://a.example", "https://b.example"}));
    const Config both = parse_config({"--port", "9100", "--workers=1", "--host", "0.0.0.0"}, env);
    EXPECT_EQ(both.port, 9100);
    EXPECT_EQ(both.workers, 1);
    EXPECT_EQ(both.host, "0.0.0.0");
    EXPECT_EQ(both.db_path, "/data/x.db");
}

TEST(Config, BadValuesAreUsageErrors) {
    EXPECT_THROW(parse_config({"--port", "70000"}, env_of({})), UsageError);
    EXPECT_THROW(parse_config({"--workers", "0"}, env_of({})), UsageError);
    EXPECT_THROW(parse_config({"--frobnicate", "1"}, env_of({})), UsageError);
    EXPECT_THROW(parse_config({"stray"}, env_of({})), UsageError);
    EXPECT_THROW(parse_config({}, env_of({{"LOOKOUT_PORT", "eighty"}})), UsageError);
    EXPECT_THROW(parse_config({"--log-level", "loud"}, env_of({})), UsageError);
}

}  // namespace
}  // namespace lookout::server
