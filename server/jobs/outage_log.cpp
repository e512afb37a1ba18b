#include "server/jobs/outage_log.h"

#include <spdlog/spdlog.h>

namespace lookout::server {

void OutageLog::lost(const std::string& reason) {
    std::lock_guard lock(mutex_);
    if (lost_.load(std::memory_order_relaxed)) return;
    lost_.store(true, std::memory_order_relaxed);
    since_ = std::chrono::steady_clock::now();
    spdlog::error("database {} unreachable; workers wait and retry: {}", location_, reason);
}

void OutageLog::reachable() {
    if (!lost_.load(std::memory_order_relaxed)) return;
    std::lock_guard lock(mutex_);
    if (!lost_.load(std::memory_order_relaxed)) return;
    lost_.store(false, std::memory_order_relaxed);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - since_).count();
    spdlog::info("database {} reachable again after {:.1f} s", location_, seconds);
}

}  // namespace lookout::server
