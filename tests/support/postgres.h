#pragma once
// Fresh PostgreSQL databases for the tests, on the server that the ctest fixture
// `postgres` starts (tests/support/postgres.sh, registered in tests/CMakeLists.txt).
// Each PostgresDatabase is a new, empty database, dropped when the object dies, so tests
// that run in parallel never see each other's rows.

#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

namespace lookout::testing {

// The admin URL of the tests' server: LOOKOUT_TEST_POSTGRES_URL, or the url file the
// fixture wrote into LOOKOUT_TEST_POSTGRES_DIR. Throws when neither is there: a
// PostgreSQL test must fail, not skip, when nobody started its server.
inline std::string postgres_admin_url() {
    if (const char* url = std::getenv("LOOKOUT_TEST_POSTGRES_URL"); url && *url) return url;
    if (const char* dir = std::getenv("LOOKOUT_TEST_POSTGRES_DIR"); dir && *dir) {
        std::ifstream file(std::string(dir) + "/url");
        std::string url;
        if (file >> url) return url;
        throw std::runtime_error(std::string("no PostgreSQL url in ") + dir +
                                 "/url: the ctest fixture postgres_start did not run or failed");
    }
    throw std::runtime_error(
        "no test PostgreSQL: run the test through ctest (fixture postgres_start), or set LOOKOUT_TEST_POSTGRES_URL");
}

// Runs one SQL statement through psql as the admin; throws when it fails.
inline void postgres_admin_exec(const std::string& sql) {
    const std::string command = "psql -X -q -v ON_ERROR_STOP=1 '" + postgres_admin_url() + "' -c \"" + sql + "\"";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("psql failed: " + sql);
}

class PostgresDatabase {
  public:
    PostgresDatabase() {
        std::random_device entropy;
        name_ = "lookout_test_" + std::to_string(entropy()) + "_" + std::to_string(entropy());
        postgres_admin_exec("CREATE DATABASE " + name_);
        const std::string admin = postgres_admin_url();
        url_ = admin.substr(0, admin.rfind('/') + 1) + name_;
    }
    ~PostgresDatabase() {
        try {
            postgres_admin_exec("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
        } catch (...) {
            // The server may be gone already (a test that stops it); the fixture's
            // cleanup deletes the whole cluster anyway.
        }
    }
    PostgresDatabase(const PostgresDatabase&) = delete;
    PostgresDatabase& operator=(const PostgresDatabase&) = delete;

    // postgresql://postgres@127.0.0.1:PORT/<name>
    const std::string& url() const { return url_; }
    const std::string& name() const { return name_; }

  private:
    std::string name_;
    std::string url_;
};

}  // namespace lookout::testing
