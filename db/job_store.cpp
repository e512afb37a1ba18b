#include "db/job_store.h"

#include <array>
#include <string>

#include "db/snapshots.h"

namespace lookout::db {
namespace {

struct StatusName {
    JobStatus status;
    std::string_view name;
};

constexpr std::array<StatusName, 5> kStatusNames{{
    {JobStatus::queued, "queued"},
    {JobStatus::running, "running"},
    {JobStatus::succeeded, "succeeded"},
    {JobStatus::failed, "failed"},
    {JobStatus::cancelled, "cancelled"},
}};

// Columns read_job() expects, in order; the heavy text columns come last.
constexpr std::string_view kJobColumns =
    "id, forest_id, status, algorithm, options_json, seed, idempotency_key, generation, generations, best_km, "
    "percent, created_at, started_at, finished_at, error, partial, cancel_requested, attempts, lower_bound_km";
constexpr int kHeavyColumn = 19;  // forest_json, result_json follow when selected

Job read_job(const Statement& row, bool with_text, bool with_snapshot = true) {
    Job job;
    job.id = JobId{row.column_int64(0)};
    job.forest_id = ForestId{row.column_int64(1)};
    job.status = parse_job_status(row.column_text(2)).value_or(JobStatus::failed);
    job.algorithm = row.column_text(3);
    job.options_json = row.column_text(4);
    // Seeds are unsigned 64-bit; SQLite stores the same bits as a signed integer.
    job.seed = static_cast<std::uint64_t>(row.column_int64(5));
    job.idempotency_key = row.column_optional_text(6);
    job.progress.generation = row.column_int(7);
    job.progress.generations = row.column_int(8);
    job.progress.best_km = row.column_optional_double(9);
    job.progress.percent = row.column_double(10);
    job.created_at = row.column_text(11);
    job.started_at = row.column_optional_text(12);
    job.finished_at = row.column_optional_text(13);
    job.error = row.column_optional_text(14);
    job.partial = row.column_int(15) != 0;
    job.cancel_requested = row.column_int(16) != 0;
    job.attempts = row.column_int(17);
    job.progress.lower_bound_km = row.column_optional_double(18);
    if (with_text) {
        if (with_snapshot) job.forest_json = row.column_text(kHeavyColumn);
        job.result_json = row.column_optional_text(kHeavyColumn + 1);
    }
    return job;
}

std::string select_one(bool with_snapshot) {
    // The snapshot lives in forest_snapshots, shared by the plans of one forest content.
    return "SELECT " + std::string(kJobColumns) +
           (with_snapshot ? ", (SELECT forest_json FROM forest_snapshots WHERE id = plans.snapshot_id)" : ", NULL") +
           ", result_json FROM plans WHERE id = ?";
}

[[noreturn]] void throw_not_found(JobId id) { throw NotFound("plan " + std::to_string(raw(id))); }

}  // namespace

std::string_view to_string(JobStatus status) {
    for (const auto& entry : kStatusNames)
        if (entry.status == status) return entry.name;
    return "failed";
}

std::optional<JobStatus> parse_job_status(std::string_view text) {
    for (const auto& entry : kStatusNames)
        if (entry.name == text) return entry.status;
    return std::nullopt;
}

bool is_terminal(JobStatus status) {
    return status == JobStatus::succeeded || status == JobStatus::failed || status == JobStatus::cancelled;
}

CreatedJob JobStore::create(const NewJob& job) {
    Transaction transaction(connection_);
    if (job.idempotency_key) {
        Statement existing(connection_,
                           "SELECT id, algorithm, options_json, seed FROM plans "
                           "WHERE forest_id = ? AND idempotency_key = ?");
        existing.bind(1, raw(job.forest_id)).bind(2, *job.idempotency_key);
        if (existing.step()) {
            const bool same = existing.column_text(1) == job.algorithm && existing.column_text(2) == job.options_json &&
                              static_cast<std::uint64_t>(existing.column_int64(3)) == job.seed;
            if (!same)
                throw Conflict("Idempotency-Key '" + *job.idempotency_key +
                               "' was already used for a different plan request of this forest");
            return {JobId{existing.column_int64(0)}, false};
        }
    }
    const std::int64_t snapshot = store_snapshot(connection_, job.forest_id, job.forest_json);
    Statement insert(connection_,
                     "INSERT INTO plans (forest_id, status, algorithm, options_json, seed, snapshot_id, "
                     "idempotency_key, generations, created_at) VALUES (?, 'queued', ?, ?, ?, ?, ?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))");
    insert.bind(1, raw(job.forest_id))
        .bind(2, job.algorithm)
        .bind(3, job.options_json)
        .bind(4, static_cast<std::int64_t>(job.seed))
        .bind(5, snapshot)
        .bind(6, job.idempotency_key)
        .bind(7, job.generations);
    insert.run();
    const auto id = JobId{connection_.last_insert_rowid()};
    transaction.commit();
    return {id, true};
}

Job JobStore::get(JobId id, bool with_snapshot) {
    Statement query(connection_, select_one(with_snapshot));
    query.bind(1, raw(id));
    if (!query.step()) throw_not_found(id);
    return read_job(query, true, with_snapshot);
}

std::optional<JobId> JobStore::find_by_idempotency_key(ForestId forest, std::string_view key) {
    Statement query(connection_, "SELECT id FROM plans WHERE forest_id = ? AND idempotency_key = ?");
    query.bind(1, raw(forest)).bind(2, key);
    if (!query.step()) return std::nullopt;
    return JobId{query.column_int64(0)};
}

Page<Job> JobStore::list(const JobFilter& filter) {
    // NULL parameters switch a filter off, so one prepared statement serves every mix.
    Statement query(connection_, "SELECT " + std::string(kJobColumns) +
                                     " FROM plans WHERE id > ?1 AND (?2 IS NULL OR forest_id = ?2) "
                                     "AND (?3 IS NULL OR status = ?3) ORDER BY id LIMIT ?4");
    query.bind(1, filter.cursor.value_or(0));
    if (filter.forest_id)
        query.bind(2, raw(*filter.forest_id));
    else
        query.bind_null(2);
    if (filter.status)
        query.bind(3, to_string(*filter.status));
    else
        query.bind_null(3);
    query.bind(4, filter.limit + 1);
    Page<Job> page;
    while (query.step()) {
        if (static_cast<int>(page.items.size()) == filter.limit) {
            page.next_cursor = raw(page.items.back().id);
            break;
        }
        page.items.push_back(read_job(query, false));
    }
    return page;
}

int JobStore::count_queued() {
    Statement query(connection_, "SELECT count(*) FROM plans WHERE status = 'queued'");
    query.step();
    return query.column_int(0);
}

std::optional<Job> JobStore::claim_next(std::string_view owner, std::int64_t lease_until_ms) {
    Transaction transaction(connection_);
    Statement oldest(connection_, "SELECT id FROM plans WHERE status = 'queued' ORDER BY id LIMIT 1");
    if (!oldest.step()) return std::nullopt;
    const auto id = JobId{oldest.column_int64(0)};
    Statement claim(connection_,
                    "UPDATE plans SET status = 'running', started_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), attempts = attempts + 1, lease_owner = ?, lease_until_ms = ?, generation = 0, best_km = NULL, "
                    "percent = 0 WHERE id = ? AND status = 'queued'");
    claim.bind(1, owner).bind(2, lease_until_ms).bind(3, raw(id)).run();
    // BEGIN IMMEDIATE already excludes other writers; the change count is the contract
    // that keeps the claim exclusive even if that ever changes.
    if (connection_.changes() != 1) return std::nullopt;
    auto job = get(id);
    transaction.commit();
    return job;
}

void JobStore::record_progress(JobId id, const JobProgress& progress, std::int64_t lease_until_ms) {
    Statement update(connection_,
                     "UPDATE plans SET generation = ?, generations = ?, best_km = ?, percent = ?, lower_bound_km = ?, "
                     "lease_until_ms = ? WHERE id = ? AND status = 'running'");
    update.bind(1, progress.generation)
        .bind(2, progress.generations)
        .bind(3, progress.best_km)
        .bind(4, progress.percent)
        .bind(5, progress.lower_bound_km)
        .bind(6, lease_until_ms)
        .bind(7, raw(id))
        .run();
}

bool JobStore::finish(JobId id, const JobOutcome& outcome) {
    Transaction transaction(connection_);
    Statement update(connection_,
                     "UPDATE plans SET status = ?, result_json = ?, partial = ?, generation = ?, generations = ?, "
                     "best_km = ?, percent = ?, lower_bound_km = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), "
                     "lease_owner = NULL, lease_until_ms = NULL WHERE id = ? AND status = 'running'");
    update.bind(1, to_string(outcome.status))
        .bind(2, outcome.result_json)
        .bind(3, outcome.partial ? 1 : 0)
        .bind(4, outcome.progress.generation)
        .bind(5, outcome.progress.generations)
        .bind(6, outcome.progress.best_km)
        .bind(7, outcome.progress.percent)
        .bind(8, outcome.progress.lower_bound_km)
        .bind(9, raw(id))
        .run();
    if (connection_.changes() != 1) return false;

    // A re-run after a crash may find rows of an earlier attempt that never committed
    // its job row; clearing them keeps the primary keys unique.
    Statement clear_convergence(connection_, "DELETE FROM convergence WHERE plan_id = ?");
    clear_convergence.bind(1, raw(id)).run();

    Statement point(connection_, "INSERT INTO convergence (plan_id, generation, best_km) VALUES (?, ?, ?)");
    for (std::size_t i = 0; i < outcome.best_km_per_generation.size(); ++i) {
        point.reset();
        point.bind(1, raw(id)).bind(2, static_cast<std::int64_t>(i + 1)).bind(3, outcome.best_km_per_generation[i]);
        point.run();
    }
    transaction.commit();
    return true;
}

void JobStore::fail(JobId id, std::string_view error) {
    Statement update(connection_,
                     "UPDATE plans SET status = 'failed', error = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), lease_owner = NULL, lease_until_ms = NULL WHERE id = ? AND status = 'running'");
    update.bind(1, error).bind(2, raw(id)).run();
}

void JobStore::release(JobId id) {
    Statement update(connection_,
                     "UPDATE plans SET status = 'queued', started_at = NULL, attempts = max(attempts - 1, 0), "
                     "lease_owner = NULL, lease_until_ms = NULL, generation = 0, best_km = NULL, percent = 0 "
                     "WHERE id = ? AND status = 'running'");
    update.bind(1, raw(id)).run();
}

CancelResult JobStore::cancel(JobId id) {
    Transaction transaction(connection_);
    Statement queued(connection_,
                     "UPDATE plans SET status = 'cancelled', cancel_requested = 1, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ? AND status = 'queued'");
    queued.bind(1, raw(id)).run();
    if (connection_.changes() == 1) {
        transaction.commit();
        return CancelResult::cancelled;
    }
    Statement running(connection_, "UPDATE plans SET cancel_requested = 1 WHERE id = ? AND status = 'running'");
    running.bind(1, raw(id)).run();
    if (connection_.changes() == 1) {
        transaction.commit();
        return CancelResult::stopping;
    }
    Statement exists(connection_, "SELECT 1 FROM plans WHERE id = ?");
    exists.bind(1, raw(id));
    if (!exists.step()) throw_not_found(id);
    return CancelResult::finished;
}

RequeueCounts JobStore::requeue_running(int max_attempts, std::int64_t expired_before_ms) {
    Transaction transaction(connection_);
    RequeueCounts counts;
    const char* stale = " WHERE status = 'running' AND (lease_until_ms IS NULL OR lease_until_ms < ?1)";
    Statement cancelled(connection_, std::string("UPDATE plans SET status = 'cancelled', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), lease_owner = NULL, lease_until_ms = NULL") +
                                         stale + " AND cancel_requested = 1");
    cancelled.bind(1, expired_before_ms).run();
    counts.cancelled = connection_.changes();
    Statement failed(connection_,
                     std::string("UPDATE plans SET status = 'failed', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), lease_owner = NULL, lease_until_ms = NULL, error = 'the server stopped during ' || "
                                 "attempts || ' attempts at this plan; giving up'") +
                         stale + " AND attempts >= ?2");
    failed.bind(1, expired_before_ms).bind(2, max_attempts).run();
    counts.failed = connection_.changes();
    Statement requeued(connection_, std::string("UPDATE plans SET status = 'queued', started_at = NULL, "
                                                "lease_owner = NULL, lease_until_ms = NULL, generation = 0, "
                                                "best_km = NULL, percent = 0") +
                                        stale);
    requeued.bind(1, expired_before_ms).run();
    counts.requeued = connection_.changes();
    transaction.commit();
    return counts;
}

int JobStore::prune_finished(int keep, std::optional<ForestId> forest) {
    Transaction transaction(connection_);
    std::vector<ForestId> forests;
    if (forest) {
        forests.push_back(*forest);
    } else {
        Statement crowded(connection_,
                          "SELECT forest_id FROM plans WHERE status IN ('succeeded', 'failed', 'cancelled') "
                          "GROUP BY forest_id HAVING count(*) > ?");
        crowded.bind(1, keep);
        while (crowded.step()) forests.push_back(ForestId{crowded.column_int64(0)});
    }
    // Newest by id: the plans asked last are the ones kept.
    Statement remove(connection_,
                     "DELETE FROM plans WHERE forest_id = ?1 AND status IN ('succeeded', 'failed', 'cancelled') "
                     "AND id NOT IN (SELECT id FROM plans WHERE forest_id = ?1 "
                     "AND status IN ('succeeded', 'failed', 'cancelled') ORDER BY id DESC LIMIT ?2)");
    int removed = 0;
    for (const auto id : forests) {
        remove.reset();
        remove.bind(1, raw(id)).bind(2, keep).run();
        removed += connection_.changes();
        delete_unused_snapshots(connection_, id);
    }
    transaction.commit();
    return removed;
}

std::vector<double> JobStore::convergence(JobId id) {
    Statement query(connection_, "SELECT best_km FROM convergence WHERE plan_id = ? ORDER BY generation");
    query.bind(1, raw(id));
    std::vector<double> best_km;
    while (query.step()) best_km.push_back(query.column_double(0));
    return best_km;
}

}  // namespace lookout::db
