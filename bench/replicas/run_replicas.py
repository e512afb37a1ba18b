#!/usr/bin/env python3
"""Plans per minute through 1, 2 and 3 `lookout serve` replicas on one PostgreSQL (and,
beside them, one replica on SQLite): the same workload every time, posted round-robin
to the replicas, timed from the first POST to the last plan's end. Every accepted plan
must succeed, and the database must hold exactly the accepted plans: a run that loses
one is reported and the script exits 1.

usage: run_replicas.py BUILD/lookout [--runs 3] [--plans 18] [--workers 2] [--replicas 1,2,3]
Starts (and always stops) its own PostgreSQL cluster (tests/support/postgres.sh); each
run gets a fresh database.
"""
import argparse
import os
import statistics
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "reliability"))
from postgres_cluster import Cluster  # noqa: E402
from service import Service, load_forest, temp_db, wait_plans  # noqa: E402

FOREST = "case3-s01"
# Deterministic plans of about a second each on an idle core (no time limit).
REQUEST = {"algorithm": "msga", "population": 100, "generations": 2500}


def start_all(services):
    threads = [threading.Thread(target=s.start, kwargs={"timeout": 60}) for s in services]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in services:
        if not s.alive():
            raise RuntimeError(f"replica on port {s.port} did not start; log {s.log_path}")


def one_run(binary, database, replicas, plans, workers, scratch):
    """Returns (plans per minute, lost plans, seconds)."""
    services = [Service(binary, database, "--workers", str(workers),
                        log_path=os.path.join(scratch, f"replica-{replicas}-{i}.log")) for i in range(replicas)]
    start_all(services)
    try:
        forest_id = services[0].json("POST", "/v1/forests", load_forest(FOREST), expect=201)["id"]
        t0 = time.time()
        accepted = [services[i % replicas].json("POST", f"/v1/forests/{forest_id}/plans",
                                                {**REQUEST, "seed": i + 1}, expect=202)["id"]
                    for i in range(plans)]
        done = wait_plans(services[-1], accepted, timeout=600)
        seconds = time.time() - t0
        listed = services[0].json("GET", f"/v1/plans?forest_id={forest_id}&limit=100", expect=200)["items"]
    finally:
        for s in services:
            s.terminate()
        for s in services:
            s.proc.wait(timeout=60)
    lost = sum(1 for p in done.values() if p["status"] != "succeeded") + abs(len(listed) - len(accepted))
    return plans * 60 / seconds, lost, seconds


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--plans", type=int, default=18)
    parser.add_argument("--workers", type=int, default=2, help="workers per replica")
    parser.add_argument("--replicas", default="1,2,3")
    args = parser.parse_args()
    counts = [int(n) for n in args.replicas.split(",") if n]

    print(f"workload: {args.plans} plans {REQUEST} on {FOREST}, distinct seeds, posted round-robin; "
          f"--workers {args.workers} per replica; {os.cpu_count()} cores; "
          f"load average before: {os.getloadavg()[0]:.2f}")
    scratch = tempfile.mkdtemp(prefix="lookout-bench-replicas-")
    failed = False
    with Cluster() as pg:
        setups = [("sqlite", 1)] + [("postgresql", n) for n in counts]
        figures = {setup: [] for setup in setups}
        # Runs interleaved over the setups, so that other work on a shared machine moves
        # every setup's figures alike.
        for run in range(args.runs):
            for backend, replicas in setups:
                database = temp_db() if backend == "sqlite" else pg.create_database(f"bench_{replicas}_{run}")
                per_minute, lost, seconds = one_run(args.binary, database, replicas, args.plans, args.workers, scratch)
                figures[(backend, replicas)].append(per_minute)
                failed |= lost > 0
                print(f"  run {run + 1}: {backend:10s} {replicas} replica(s): {seconds:6.1f} s, "
                      f"{per_minute:6.1f} plans/min, lost {lost}", flush=True)
    print(f"{'backend':10s} {'replicas':>8s} {'median plans/min':>17s}   runs")
    for (backend, replicas), values in figures.items():
        print(f"{backend:10s} {replicas:8d} {statistics.median(values):17.1f}   "
              + " ".join(f"{v:.1f}" for v in values))
    print(f"load average after: {os.getloadavg()[0]:.2f}; nothing lost: {'yes' if not failed else 'NO'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
