#pragma once
// What `lookout serve` runs with: listening address, database, workers and the limits.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "api/forest_json.h"
#include "api/plan_json.h"

namespace lookout::server {

struct Config {
    std::string host = "127.0.0.1";
    int port = 8080;              // 0: any free port (tests)
    std::string db_path = "lookout.db";
    int workers = 2;              // solver threads
    int http_threads = 8;         // httplib's request pool
    int max_queue = 1000;         // queued plans beyond which POST .../plans answers 503
    int retry_after_s = 2;        // Retry-After of 202 (poll interval) and 503 answers
    std::size_t max_body_bytes = 8 * 1024 * 1024;
    int read_timeout_s = 10;
    int write_timeout_s = 10;
    int keep_alive_timeout_s = 5;
    int progress_interval_ms = 1000;  // progress reaches the DB at most this often
    int lease_ms = 30000;             // a running job's lease, renewed with each progress write
    int max_attempts = 3;             // a job the process died on this many times fails
    int drain_seconds = 10;           // on SIGTERM, running jobs get this long to finish
    std::string log_level = "info";
    std::vector<std::string> cors_origins;  // web origins allowed to call the API ("*": any)
    api::InputLimits input;
    api::PlanLimits plan;
};

// Reads a value of the environment; std::getenv in production, a map in tests.
using EnvLookup = std::function<std::optional<std::string>(const std::string& name)>;
EnvLookup process_env();

// The usage text of `lookout serve`.
const char* serve_usage();

// Config from `lookout serve` arguments, each option also read from the environment
// (--port <- LOOKOUT_PORT, --db <- LOOKOUT_DB, ...); the command line wins over the
// environment, which wins over the defaults. Throws UsageError naming the bad value.
Config parse_config(const std::vector<std::string>& args, const EnvLookup& env);

// One line for the startup log.
std::string describe(const Config& config);

}  // namespace lookout::server
