#include "server/jobs/job_queue.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "api/problem.h"
#include "server/jobs/run_job.h"
#include "solver/instance.h"

namespace lookout::server {
namespace {

using Clock = std::chrono::steady_clock;

// How long an idle worker sleeps before looking at the table again on its own, in case
// a job was queued by something that did not notify (another process, a re-queue).
constexpr std::chrono::milliseconds kIdlePoll{1000};

// Backoff between attempts at a job's final write: short first (a writer's transaction
// is milliseconds), then at most a few seconds apart.
constexpr std::chrono::milliseconds kFirstRetry{25};
constexpr std::chrono::milliseconds kMaxRetry{2000};
// A shutdown still gives the write that puts a job back to queued this long.
constexpr std::chrono::milliseconds kReleaseWindow{2000};

// What a failed job shows its client: our own messages about the request, never the
// text of an unexpected exception (that goes to the log).
std::string public_reason(const std::exception& error) {
    if (dynamic_cast<const solver::InfeasibleInstance*>(&error) || dynamic_cast<const std::invalid_argument*>(&error))
        return error.what();
    if (const auto* invalid = dynamic_cast<const api::ValidationError*>(&error)) {
        std::string reason = invalid->title();
        for (const auto& field : invalid->errors()) reason += "; " + field.pointer + ": " + field.detail;
        return reason;
    }
    return "internal error while solving; see the server log";
}

// Sleeps for `delay` unless `stop` is requested first; false when it was.
bool sleep_unless_stopped(std::stop_token stop, std::chrono::milliseconds delay) {
    std::mutex mutex;
    std::condition_variable_any woken;
    std::unique_lock lock(mutex);
    woken.wait_for(lock, stop, delay, [] { return false; });
    return !stop.stop_requested();
}

const char* ending_name(int ending) {
    static const char* const names[] = {"result", "failure", "return to the queue"};
    return names[ending];
}

}  // namespace

JobQueue::JobQueue(JobQueueOptions options) : options_(std::move(options)) {}

JobQueue::~JobQueue() { stop(); }

void JobQueue::start() {
    std::lock_guard lock(mutex_);
    if (!threads_.empty()) return;
    draining_ = false;
    for (int i = 0; i < options_.workers; ++i)
        threads_.emplace_back([this](std::stop_token stop) { work(stop); });
}

void JobQueue::notify() {
    {
        std::lock_guard lock(mutex_);
        ++notifications_;
    }
    wake_.notify_one();
}

db::CancelResult JobQueue::cancel(db::Connection& connection, db::JobId id) {
    // The database decides, without our lock: a claim is a database transaction too, so
    // the job is either still queued (and never runs) or claimed (and stopped below).
    const db::CancelResult result = db::JobStore(connection).cancel(id);
    if (result == db::CancelResult::stopping) {
        std::lock_guard lock(mutex_);
        if (auto it = running_.find(id); it != running_.end()) {
            it->second->cancelled = true;
            it->second->stop.request_stop();
        } else {
            // Claimed by a worker that has not registered it yet; it looks here.
            cancelled_before_start_.insert(id);
        }
    }
    return result;
}

int JobQueue::running() const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(running_.size());
}

void JobQueue::stop_claiming() {
    {
        std::lock_guard lock(mutex_);
        draining_ = true;
    }
    wake_.notify_all();
}

void JobQueue::stop(std::chrono::milliseconds grace) {
    {
        std::unique_lock lock(mutex_);
        if (threads_.empty()) return;
        draining_ = true;
        wake_.notify_all();
        if (grace.count() > 0) idle_.wait_for(lock, grace, [this] { return running_.empty(); });
    }
    for (auto& thread : threads_) thread.request_stop();
    for (auto& thread : threads_) thread.join();
    std::lock_guard lock(mutex_);
    threads_.clear();
}

bool JobQueue::wait_for_work(std::stop_token stop, std::uint64_t& seen, bool idle) {
    std::unique_lock lock(mutex_);
    if (idle) wake_.wait_for(lock, stop, kIdlePoll, [&] { return draining_ || notifications_ != seen; });
    // Taken before the claim: a notify() from now on makes the next wait return at once,
    // so a job committed while this claim found none is not left waiting for the poll.
    seen = notifications_;
    return !stop.stop_requested() && !draining_;
}

std::shared_ptr<JobQueue::RunningJob> JobQueue::register_running(const db::Job& job) {
    auto running = std::make_shared<RunningJob>();
    std::lock_guard lock(mutex_);
    if (cancelled_before_start_.erase(job.id) > 0 || job.cancel_requested) {
        running->cancelled = true;
        running->stop.request_stop();
    }
    running_[job.id] = running;
    return running;
}

void JobQueue::unregister_running(db::JobId id) {
    {
        std::lock_guard lock(mutex_);
        running_.erase(id);
        cancelled_before_start_.erase(id);
    }
    idle_.notify_all();
}

bool JobQueue::cancelled_by_client(const RunningJob& running) const {
    std::lock_guard lock(mutex_);
    return running.cancelled;
}

void JobQueue::work(std::stop_token stop) {
    // Nothing escapes a worker thread: every failure is logged and, where a job is
    // concerned, stored with it.
    std::unique_ptr<db::Connection> connection;
    try {
        connection = std::make_unique<db::Connection>(options_.db_path);
    } catch (const std::exception& e) {
        spdlog::critical("worker cannot open {}: {}", options_.db_path, e.what());
        return;
    }
    db::JobStore store(*connection);
    std::uint64_t seen = 0;
    bool idle = false;  // whatever is queued already is claimed at once
    while (wait_for_work(stop, seen, idle)) {
        std::optional<db::Job> job;
        try {
            // BEGIN IMMEDIATE may wait out another writer's busy timeout: outside mutex_.
            job = store.claim_next(options_.owner, options_.lease);
        } catch (const std::exception& e) {
            spdlog::error("worker cannot claim a plan: {}", e.what());
            idle = true;
            continue;
        }
        idle = !job;
        if (!job) continue;
        const auto running = register_running(*job);
        run_claimed(store, *job, *running, stop);
        unregister_running(job->id);
    }
}

void JobQueue::run_claimed(db::JobStore& store, const db::Job& job, RunningJob& running, std::stop_token worker_stop) {
    const auto id = db::raw(job.id);
    const auto started = Clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
    bool stopping = false;
    {
        std::lock_guard lock(mutex_);
        stopping = draining_ && !running.cancelled;
    }
    if (stopping) {
        // Claimed while the server began to stop: it goes back untouched.
        settle(store, job, running, worker_stop, Ending::release, {}, {});
        return;
    }
    spdlog::info("plan {} running: algorithm={} seed={} attempt={}", id, job.algorithm, job.seed, job.attempts);
    // A shutdown stops the solver too; a job it cut short goes back to the queue.
    std::stop_callback on_shutdown(worker_stop, [&running] { running.stop.request_stop(); });

    auto last_write = started;
    auto on_progress = [&](const solver::Progress& progress) {
        const auto now = Clock::now();
        if (now - last_write < options_.progress_interval) return;
        last_write = now;
        try {
            store.record_progress(job.id, options_.owner, to_job_progress(progress), options_.lease);
        } catch (const std::exception& e) {
            // Progress is advisory; a busy database must not end the run.
            spdlog::warn("plan {}: progress not stored: {}", id, e.what());
        }
    };

    db::JobOutcome outcome;
    try {
        outcome = run_job(job, running.stop.get_token(), on_progress);
    } catch (const std::exception& e) {
        spdlog::error("plan {} failed after {:.2f} s: {}", id, seconds(), e.what());
        settle(store, job, running, worker_stop, Ending::fail, {}, public_reason(e));
        return;
    } catch (...) {
        // Not a std::exception: nothing to say about it but that it happened.
        spdlog::error("plan {} failed after {:.2f} s: unknown exception", id, seconds());
        settle(store, job, running, worker_stop, Ending::fail, {}, "internal error while solving; see the server log");
        return;
    }
    if (!cancelled_by_client(running) && worker_stop.stop_requested() && outcome.partial) {
        settle(store, job, running, worker_stop, Ending::release, {}, {});
        return;
    }
    const double solve_seconds = seconds();
    const bool partial = outcome.partial;
    const auto best_km = outcome.progress.best_km.value_or(0);
    const int generations = outcome.progress.generation;
    const bool kept = outcome.result_json.has_value();
    settle(store, job, running, worker_stop, Ending::finish, std::move(outcome), {});
    if (cancelled_by_client(running))
        spdlog::info("plan {} cancelled after {:.2f} s, best-so-far kept: {}", id, solve_seconds, kept ? "yes" : "no");
    else if (!partial)
        spdlog::info("plan {} solved in {:.2f} s: total_km={:.3f} generations={}", id, solve_seconds, best_km,
                     generations);
}

void JobQueue::settle(db::JobStore& store, const db::Job& job, const RunningJob& running, std::stop_token worker_stop,
                      Ending ending, db::JobOutcome outcome, std::string reason) {
    const auto id = db::raw(job.id);
    const auto started = Clock::now();
    // Until a shutdown, putting the job back to queued is tried for as long as it takes:
    // it is the last true state left, and meanwhile running() counts the job.
    const auto window = [&](Ending e) {
        return e == Ending::release ? Clock::time_point::max() : Clock::now() + options_.store_window;
    };
    auto deadline = window(ending);
    auto delay = kFirstRetry;
    bool last_busy = false;
    std::string last_error;
    for (int attempt = 1;; ++attempt) {
        try {
            switch (ending) {
            case Ending::finish:
                // A cancel that came while the result was being written still counts.
                outcome.status = cancelled_by_client(running) ? db::JobStatus::cancelled : db::JobStatus::succeeded;
                if (!store.finish(job.id, options_.owner, outcome))
                    spdlog::warn("plan {} was no longer running when it finished; result dropped", id);
                else if (attempt > 1)
                    spdlog::info("plan {}: result stored at attempt {}, {:.1f} s after the first", id, attempt,
                                 std::chrono::duration<double>(Clock::now() - started).count());
                break;
            case Ending::fail:
                store.fail(job.id, options_.owner, reason);
                break;
            case Ending::release:
                if (store.release(job.id, options_.owner))
                    spdlog::info("plan {} queued again", id);
                else
                    spdlog::warn("plan {} was no longer running under this process; left as it is", id);
                break;
            }
            return;
        } catch (const db::Error& e) {
            last_busy = e.is_busy();
            last_error = e.what();
        } catch (const std::exception& e) {
            // Not the database: trying the same write again would fail the same way.
            last_busy = false;
            last_error = e.what();
            if (ending != Ending::release) deadline = Clock::now();
        }
        spdlog::warn("plan {}: {} not stored (attempt {}): {}", id, ending_name(static_cast<int>(ending)), attempt,
                     last_error);
        const bool stopping = worker_stop.stop_requested();
        if (ending == Ending::release) {
            // A shutdown leaves this write a short while, then the next start re-queues.
            if (stopping) deadline = std::min(deadline, Clock::now() + kReleaseWindow);
            if (Clock::now() + delay < deadline) {
                if (stopping)
                    std::this_thread::sleep_for(delay);
                else
                    sleep_unless_stopped(worker_stop, delay);
                delay = std::min(delay * 2, kMaxRetry);
                continue;
            }
            spdlog::error("plan {} left running in the database until the next start: {}", id, last_error);
            return;
        }
        if (!stopping && Clock::now() + delay < deadline && sleep_unless_stopped(worker_stop, delay)) {
            delay = std::min(delay * 2, kMaxRetry);
            continue;
        }
        if (ending == Ending::finish && !worker_stop.stop_requested() && !last_busy) {
            // Out of time with a storage error (disk full, read-only, I/O): say so. The
            // result is lost; the same request can be sent again.
            ending = Ending::fail;
            reason = "the plan was solved but its result could not be stored: " + last_error;
        } else {
            // A lock held longer than the window, or a shutdown: the same seed gives the
            // same plan again later.
            ending = Ending::release;
        }
        spdlog::warn("plan {}: storing its {} instead", id, ending_name(static_cast<int>(ending)));
        deadline = window(ending);
        delay = kFirstRetry;
    }
}

}  // namespace lookout::server
