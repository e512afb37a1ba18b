#pragma once
// Plan jobs and their convergence: the durable queue the workers claim from.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/forest_store.h"
#include "db/ids.h"
#include "db/sqlite.h"

namespace lookout::db {

enum class JobStatus { queued, running, succeeded, failed, cancelled };

// Names match the JSON strings; parse returns nullopt for anything else.
std::string_view to_string(JobStatus status);
std::optional<JobStatus> parse_job_status(std::string_view text);
// succeeded, failed and cancelled: the job will not change any more.
bool is_terminal(JobStatus status);

struct JobProgress {
    int generation = 0;
    int generations = 0;
    std::optional<double> best_km;
    double percent = 0;
    std::optional<double> lower_bound_km;  // a branch-and-cut's bound so far
};

// One plan job. forest_json and result_json are left empty by list().
struct Job {
    JobId id{};
    ForestId forest_id{};
    JobStatus status = JobStatus::queued;
    std::string algorithm;
    std::string options_json;  // the plan request's options as the client sent them, normalised
    std::uint64_t seed = 1;
    std::string forest_json;   // the forest document as it was when the plan was asked
                               // (stored once per forest content, shared between plans)
    std::optional<std::string> idempotency_key;
    JobProgress progress;
    std::string created_at;  // ISO-8601 UTC
    std::optional<std::string> started_at;
    std::optional<std::string> finished_at;
    std::optional<std::string> error;
    std::optional<std::string> result_json;  // the plan document
    bool partial = false;                    // result_json is a best-so-far plan of a stopped run
    bool cancel_requested = false;
    int attempts = 0;
};

// What POST .../plans stores.
struct NewJob {
    ForestId forest_id{};
    std::string algorithm;
    std::string options_json;
    std::uint64_t seed = 1;
    std::string forest_json;
    std::optional<std::string> idempotency_key;
    int generations = 0;  // the planned number, for progress before the first report
};

struct CreatedJob {
    JobId id{};
    bool created = false;  // false: an earlier request with the same idempotency key made it
};

// How a run ended, written by finish() in one transaction.
struct JobOutcome {
    JobStatus status = JobStatus::succeeded;  // succeeded or cancelled
    std::optional<std::string> result_json;  // absent when a stop came before any plan
    bool partial = false;
    std::vector<double> best_km_per_generation;
    JobProgress progress;
};

struct JobFilter {
    std::optional<ForestId> forest_id;
    std::optional<JobStatus> status;
    int limit = 50;
    std::optional<std::int64_t> cursor;  // list ids after this one
};

// What cancel() found.
enum class CancelResult {
    cancelled,  // it was queued and now never runs
    stopping,   // it is running; the worker was asked to stop and keeps its best-so-far plan
    finished,   // it had already ended; nothing changed
};

// What requeue_running() did at startup.
struct RequeueCounts {
    int requeued = 0;
    int failed = 0;     // out of attempts
    int cancelled = 0;  // a cancel was asked before the process died
};

// Reads and writes through one Connection (so one thread). Writes run in their own
// Transaction (a savepoint inside the caller's). Unknown ids throw NotFound.
class JobStore {
  public:
    explicit JobStore(Connection& connection) : connection_(connection) {}

    // Inserts a queued job. With an idempotency key already used for this forest it
    // returns that job instead (created = false); Conflict when the earlier request
    // asked for something else.
    CreatedJob create(const NewJob& job);
    // The job; with_snapshot = false leaves forest_json empty (it is the largest column and
    // only the worker and the GeoJSON views need it).
    Job get(JobId id, bool with_snapshot = true);
    // The job an earlier request with this idempotency key created for the forest.
    std::optional<JobId> find_by_idempotency_key(ForestId forest, std::string_view key);
    // Jobs in id order (oldest first) after filter.cursor, at most filter.limit.
    Page<Job> list(const JobFilter& filter);
    int count_queued();

    // Claims the oldest queued job for owner (BEGIN IMMEDIATE, and only a change count
    // of 1 counts), starting its attempt and its lease. nullopt when none is queued.
    std::optional<Job> claim_next(std::string_view owner, std::int64_t lease_until_ms);
    // Stores progress and renews the lease, if the job is still running.
    void record_progress(JobId id, const JobProgress& progress, std::int64_t lease_until_ms);
    // Stores the result and convergence, and ends the job; false (nothing
    // written) when the job is no longer running.
    bool finish(JobId id, const JobOutcome& outcome);
    // Ends a running job as failed with a reason.
    void fail(JobId id, std::string_view error);
    // Puts a running job back to queued without counting the attempt (graceful stop).
    void release(JobId id);
    CancelResult cancel(JobId id);

    // At startup: every job left running by a dead process goes back to queued (same
    // seed, so the same result), or to failed once it used max_attempts, or to
    // cancelled if a cancel was asked. Only leases older than expired_before_ms count.
    RequeueCounts requeue_running(int max_attempts, std::int64_t expired_before_ms = INT64_MAX);

    // Retention: deletes the finished (succeeded, failed, cancelled) plans of forest
    // beyond the keep newest, with their convergence and any snapshot no plan
    // uses any more; every forest when forest is absent. The number of plans deleted.
    int prune_finished(int keep, std::optional<ForestId> forest = std::nullopt);

    std::vector<double> convergence(JobId id);

  private:
    Connection& connection_;
};

}  // namespace lookout::db
