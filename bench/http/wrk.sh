#!/usr/bin/env bash
# GET of a finished case3 plan under wrk through a `lookout serve` on SQLite and one on
# PostgreSQL (a throw-away cluster, tests/support/postgres.sh), side by side with a bare
# cpp-httplib handler returning the same bytes (bench/http/bare_server.cpp). A finished
# plan's document is served from memory after its first read, so GET of the forest
# document (read from the database every time) is measured on both backends too.
#
# usage: bench/http/wrk.sh [SECONDS] [CONNECTIONS] [WRK_THREADS]
# Builds build/bare_server with g++ when it is missing or older than its source.
set -euo pipefail
source "$(dirname "$0")/common.sh"

SECONDS_EACH=${1:-10}
CONNECTIONS=${2:-8}
THREADS=${3:-2}
BARE=${BARE:-$ROOT/build/bare_server}
if [ ! -x "$BARE" ] || [ "$HTTP_BENCH_DIR/bare_server.cpp" -nt "$BARE" ]; then
    mkdir -p "$(dirname "$BARE")"
    g++ -std=c++20 -O2 -o "$BARE" "$HTTP_BENCH_DIR/bare_server.cpp" $(pkg-config --cflags --libs cpp-httplib) -pthread
fi

SQLITE_PORT=18701 BARE_PORT=18702 PG_PORT=18703
start_postgres
start_lookout "$SQLITE_PORT" 2
start_lookout "$PG_PORT" 2 "$POSTGRES_URL"
for port in "$SQLITE_PORT" "$PG_PORT"; do
    forest=$(create_forest "$port" "$ROOT/bench/instances/case3-s01.json")
    plan=$(submit_plan "$port" "$forest" '{"algorithm": "memetic", "seed": 1}')
    wait_plan "$port" "$plan"
    curl -s -o "$SCRATCH/plan-$port.json" "http://127.0.0.1:$port$plan"
done
# Both backends number from 1 and plan alike: the same path, the same result (only the
# timestamps differ).
python3 -c 'import json, sys; a, b = (json.load(open(f))["result"] for f in sys.argv[1:]); sys.exit(a != b)' \
    "$SCRATCH/plan-$SQLITE_PORT.json" "$SCRATCH/plan-$PG_PORT.json" ||
    { echo "the plans on SQLite and PostgreSQL differ" >&2; exit 1; }
cp "$SCRATCH/plan-$SQLITE_PORT.json" "$SCRATCH/plan.json"
echo "body: $(wc -c < "$SCRATCH/plan.json") bytes of $plan; wrk -t$THREADS -c$CONNECTIONS -d${SECONDS_EACH}s, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"

"$BARE" "$BARE_PORT" "$SCRATCH/plan.json" &
SERVER_PIDS+=($!)
wait_for_port "$BARE_PORT"
cmp -s "$SCRATCH/plan.json" <(curl -s "http://127.0.0.1:$BARE_PORT$plan") || { echo "bare server bytes differ" >&2; exit 1; }

run() {  # NAME PORT PATH
    local out
    out=$(wrk -t"$THREADS" -c"$CONNECTIONS" -d"${SECONDS_EACH}s" --latency "http://127.0.0.1:$2$3")
    echo "$out" > "$SCRATCH/wrk-$1.txt"
    local rps p50 p99 errors
    rps=$(echo "$out" | awk '/Requests\/sec/ {print $2}')
    p50=$(echo "$out" | awk '$1 == "50%" {print $2}')
    p99=$(echo "$out" | awk '$1 == "99%" {print $2}')
    errors=$(echo "$out" | grep -E 'Non-2xx|Socket errors' | tr '\n' ' ' || true)
    printf '%-16s %10s req/s   p50 %8s   p99 %8s   %s\n' "$1" "$rps" "$p50" "$p99" "${errors:-no errors}"
    echo "$rps" > "$SCRATCH/rps-$1"
}
ratio() {  # LABEL A B: A / B in per cent
    awk -v a="$(cat "$SCRATCH/rps-$2")" -v b="$(cat "$SCRATCH/rps-$3")" -v l="$1" 'BEGIN {printf "  %s = %.1f %%\n", l, 100 * a / b}'
}
# Alternating rounds, because other work on a shared machine moves every figure.
ROUNDS=${ROUNDS:-2}
for round in $(seq 1 "$ROUNDS"); do
    echo "round $round:"
    run plan-sqlite "$SQLITE_PORT" "$plan"
    run plan-postgresql "$PG_PORT" "$plan"
    run plan-bare "$BARE_PORT" "$plan"
    run forest-sqlite "$SQLITE_PORT" "$forest"
    run forest-postgresql "$PG_PORT" "$forest"
    ratio "plan: sqlite / bare" plan-sqlite plan-bare
    ratio "plan: postgresql / sqlite" plan-postgresql plan-sqlite
    ratio "forest: postgresql / sqlite" forest-postgresql forest-sqlite
done
