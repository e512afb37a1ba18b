#include "server/http/thread_connections.h"

#include <spdlog/spdlog.h>

namespace lookout::server {

db::Connection& ThreadConnections::get() {
    const auto id = std::this_thread::get_id();
    db::Connection* existing = nullptr;
    {
        std::lock_guard lock(mutex_);
        if (auto it = connections_.find(id); it != connections_.end()) existing = it->second.get();
    }
    if (existing) {
        // Opened while the file was read-only, or broken by an I/O error: open it again
        // so that this request sees the file as it is now. A thread keeps its connection
        // for ever, so without this it would fail until the process restarts.
        if (existing->needs_reopen() && existing->idle()) {
            try {
                existing->reopen();
            } catch (const db::Error& e) {
                spdlog::warn("cannot reopen {}: {}", existing->location(), e.what());
            }
        }
        return *existing;
    }
    // Open outside the lock: opening waits on the file, other threads need not.
    auto connection = std::make_unique<db::Connection>(db_path_);
    std::lock_guard lock(mutex_);
    auto& slot = connections_[id];
    slot = std::move(connection);
    return *slot;
}

}  // namespace lookout::server
