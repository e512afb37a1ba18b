#!/usr/bin/env python3
"""60 s of wrk on loopback with mixed reads (health, forest, plan, GeoJSON) while plans
are submitted and solved. Reports requests/s, p50/p99, errors, non-2xx, the submitter's
statuses (202, or 503 when the queue is full) and the server's RSS before and after.

usage: run_load.py BUILD/lookout [--seconds 60] [--connections 16] [--threads 2] [--warmup 10]
"""
import argparse
import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "reliability"))
from service import Service, load_forest, temp_db, wait_plans  # noqa: E402


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def proc_threads(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"Threads:\s+(\d+)", f.read()).group(1))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("--seconds", type=int, default=60)
    parser.add_argument("--connections", type=int, default=16)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--warmup", type=int, default=10, help="seconds of the same load before the baseline")
    args = parser.parse_args()

    service = Service(args.binary, temp_db()).start()
    fid = service.json("POST", "/v1/forests", load_forest("case3-s01"), expect=201)["id"]
    pid = service.json("POST", f"/v1/forests/{fid}/plans", {"algorithm": "memetic"}, expect=202)["id"]
    wait_plans(service, [pid])
    rss_start = rss_kb(service.proc.pid)
    paths = ["/v1/health", f"/v1/forests/{fid}", f"/v1/plans/{pid}", f"/v1/plans/{pid}/geojson",
             f"/v1/forests/{fid}/geojson"]
    lua = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mixed_reads.lua")
    statuses = {}
    stop = threading.Event()

    def submit():
        seed = 1
        while not stop.is_set():
            status, _, _ = service.request("POST", f"/v1/forests/{fid}/plans",
                                           {"algorithm": "msga", "seed": seed, "generations": 500})
            statuses[status] = statuses.get(status, 0) + 1
            seed += 1
            time.sleep(0.05)

    def wrk(seconds):
        return subprocess.run(["wrk", f"-t{args.threads}", f"-c{args.connections}", f"-d{seconds}s", "--latency",
                               "-s", lua, f"http://127.0.0.1:{service.port}", "--"] + paths,
                              capture_output=True, text=True, check=True)

    # Warm up with the same mix, so that the baseline has every HTTP thread, its SQLite
    # connection and malloc arena in place: RSS after vs before then measures growth
    # over the run (a leak), not start-up.
    submitter = threading.Thread(target=submit)
    submitter.start()
    wrk(args.warmup)
    rss_before = rss_kb(service.proc.pid)
    threads_before = proc_threads(service.proc.pid)
    statuses.clear()
    samples = []  # RSS every 10 s of the run: a leak shows as a steady climb

    def sample():
        while not stop.wait(10):
            samples.append(rss_kb(service.proc.pid))

    sampler = threading.Thread(target=sample)
    sampler.start()
    wrk_run = wrk(args.seconds)
    stop.set()
    submitter.join()
    sampler.join()
    rss_after = rss_kb(service.proc.pid)
    threads_after = proc_threads(service.proc.pid)
    db_mb = os.path.getsize(service.db_path) / 1e6
    out = wrk_run.stdout
    rps = float(re.search(r"Requests/sec:\s+([\d.]+)", out).group(1))
    non2xx = int(m.group(1)) if (m := re.search(r"Non-2xx or 3xx responses: (\d+)", out)) else 0
    socket_errors = re.search(r"Socket errors:.*", out)
    p50 = float(re.search(r"p50_ms ([\d.]+)", out).group(1))
    p99 = float(re.search(r"p99_ms ([\d.]+)", out).group(1))
    alive = service.alive()
    service.terminate()
    service.proc.wait(timeout=60)
    growth = 100.0 * (rss_after - rss_before) / rss_before
    print(f"wrk {args.seconds}s, {args.threads} threads, {args.connections} connections, paths {paths}")
    print(f"requests/s {rps:.0f}, p50 {p50:.3f} ms, p99 {p99:.3f} ms, non-2xx {non2xx}, "
          f"socket errors: {socket_errors.group(0) if socket_errors else 'none'}")
    print(f"plan submissions meanwhile: {dict(sorted(statuses.items()))}")
    print(f"server RSS at start {rss_start} kB, after the {args.warmup} s warm-up {rss_before} kB; "
          f"before the run {rss_before} kB, after {rss_after} kB ({growth:+.1f}%), threads {threads_before} -> "
          f"{threads_after}, database {db_mb:.1f} MB, alive after: {alive}")
    print(f"RSS every 10 s of the run (kB): {samples}")
    ok = non2xx == 0 and socket_errors is None and set(statuses) <= {202, 503} and abs(growth) <= 10 and alive
    print("load:", "1 passed, 0 failed" if ok else "0 passed, 1 failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
