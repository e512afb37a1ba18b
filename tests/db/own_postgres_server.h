#pragma once
// A PostgreSQL server of the test's own (tests/support/postgres.sh in a temporary
// directory), for tests that stop and start it: the shared fixture server stays up.

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/support/temp_dir.h"

namespace lookout::testing {

class OwnPostgresServer {
  public:
    OwnPostgresServer() : dir_(dir_holder_.file("pg")) {
        run("start");
        std::ifstream file(dir_ + "/url");
        if (!(file >> url_)) throw std::runtime_error("postgres.sh start wrote no url in " + dir_);
    }
    ~OwnPostgresServer() {
        try {
            run("stop");
        } catch (...) {
        }
    }
    OwnPostgresServer(const OwnPostgresServer&) = delete;
    OwnPostgresServer& operator=(const OwnPostgresServer&) = delete;

    const std::string& url() const { return url_; }
    // Stopped (immediate, as a crash would) and started again on the same port.
    void restart() { run("restart"); }
    void halt() { run("halt"); }

  private:
    void run(const std::string& action) {
        const std::string command =
            std::string(LOOKOUT_SOURCE_DIR) + "/tests/support/postgres.sh " + action + " '" + dir_ + "' >/dev/null";
        if (std::system(command.c_str()) != 0) throw std::runtime_error("postgres.sh " + action + " failed");
    }

    TempDir dir_holder_;
    std::string dir_;
    std::string url_;
};

}  // namespace lookout::testing
