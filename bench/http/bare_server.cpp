// The baseline for bench/http/wrk.sh: a bare cpp-httplib server that answers
// GET /v1/plans/{id} with fixed bytes (a plan document Lookout served), with the same
// thread pool and keep-alive settings as `lookout serve`. No database, no JSON, no log.
//
// usage: bare_server PORT BODY_FILE [THREADS]

#include <httplib.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: bare_server PORT BODY_FILE [THREADS]\n";
        return 2;
    }
    const int port = std::atoi(argv[1]);
    std::ifstream in(argv[2], std::ios::binary);
    if (!in) {
        std::cerr << "bare_server: cannot read " << argv[2] << "\n";
        return 1;
    }
    std::ostringstream text;
    text << in.rdbuf();
    const std::string body = text.str();
    const std::size_t threads = argc > 3 ? static_cast<std::size_t>(std::atoi(argv[3])) : 8;

    std::signal(SIGPIPE, SIG_IGN);
    httplib::Server server;
    server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    server.set_keep_alive_max_count(1000);
    server.set_keep_alive_timeout(5);
    server.set_tcp_nodelay(true);
    server.Get(R"(/v1/plans/(\d+))", [&body](const httplib::Request&, httplib::Response& response) {
        response.set_content(body, "application/json");
    });
    if (!server.listen("127.0.0.1", port)) {
        std::cerr << "bare_server: cannot listen on " << port << "\n";
        return 1;
    }
    return 0;
}
