#pragma once
// The lease keeper: one thread per process with a database connection of its own that
// keeps this process's claims alive and hears what other replicas did:
//  - renews the leases of every job this process runs, every third of the lease, so a
//    long solve with rare progress writes keeps its claim;
//  - re-queues jobs whose lease ran out by the database's clock (a replica that died)
//    every few seconds, so any live replica takes them over;
//  - listens for queued jobs (wakes the workers) and for cancels (stops a local run
//    within a second, wherever the client sent the cancel), and polls for cancels once a
//    second as well, for the notifications a lost connection missed.
// The same code serves SQLite, where nothing notifies and the poll does the work.

#include <chrono>
#include <functional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "db/ids.h"

namespace lookout::server {

class OutageLog;

struct LeaseKeeperOptions {
    std::string database;  // as db::Connection takes it
    std::string owner;     // this process's lease owner
    std::chrono::milliseconds lease{30000};
    int max_attempts = 3;  // a job that lost its replica this many times fails
};

struct LeaseKeeperEvents {
    // Jobs became claimable: one (a notification), or possibly many (a re-queue, or a
    // reconnect after which missed notifications are unknown).
    std::function<void(bool many)> jobs_queued;
    // Clients cancelled these jobs. ours: this process holds their leases (the poll);
    // else they may run anywhere (a notification).
    std::function<void(const std::vector<db::JobId>&, bool ours)> cancelled;
};

class LeaseKeeper {
  public:
    LeaseKeeper(LeaseKeeperOptions options, OutageLog& outages, LeaseKeeperEvents events);
    ~LeaseKeeper() { stop(); }
    LeaseKeeper(const LeaseKeeper&) = delete;
    LeaseKeeper& operator=(const LeaseKeeper&) = delete;

    void start();
    // Joins the thread; leases are renewed no more (they run out unless released).
    void stop();

  private:
    void run(std::stop_token stop);

    LeaseKeeperOptions options_;
    OutageLog& outages_;
    LeaseKeeperEvents events_;
    std::jthread thread_;
};

}  // namespace lookout::server
