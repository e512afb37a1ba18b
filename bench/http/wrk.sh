#!/usr/bin/env bash
# GET /v1/plans/{pid} of a finished case3 plan under wrk, side by side with a bare
# cpp-httplib handler returning the same bytes (bench/http/bare_server.cpp).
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

LOOKOUT_PORT=18701 BARE_PORT=18702
start_lookout "$LOOKOUT_PORT" 2
forest=$(create_forest "$LOOKOUT_PORT" "$ROOT/bench/instances/case3-s01.json")
plan=$(submit_plan "$LOOKOUT_PORT" "$forest" '{"algorithm": "memetic", "seed": 1}')
wait_plan "$LOOKOUT_PORT" "$plan"
curl -s -o "$SCRATCH/plan.json" "http://127.0.0.1:$LOOKOUT_PORT$plan"
echo "body: $(wc -c < "$SCRATCH/plan.json") bytes of $plan; wrk -t$THREADS -c$CONNECTIONS -d${SECONDS_EACH}s, $(nproc) cores"

"$BARE" "$BARE_PORT" "$SCRATCH/plan.json" &
SERVER_PIDS+=($!)
wait_for_port "$BARE_PORT"
cmp -s "$SCRATCH/plan.json" <(curl -s "http://127.0.0.1:$BARE_PORT$plan") || { echo "bare server bytes differ" >&2; exit 1; }

run() {  # NAME PORT
    local out
    out=$(wrk -t"$THREADS" -c"$CONNECTIONS" -d"${SECONDS_EACH}s" --latency "http://127.0.0.1:$2$plan")
    echo "$out" > "$SCRATCH/wrk-$1.txt"
    local rps p50 p99 errors
    rps=$(echo "$out" | awk '/Requests\/sec/ {print $2}')
    p50=$(echo "$out" | awk '$1 == "50%" {print $2}')
    p99=$(echo "$out" | awk '$1 == "99%" {print $2}')
    errors=$(echo "$out" | grep -E 'Non-2xx|Socket errors' | tr '\n' ' ' || true)
    printf '%-8s %10s req/s   p50 %8s   p99 %8s   %s\n' "$1" "$rps" "$p50" "$p99" "${errors:-no errors}"
    echo "$rps" > "$SCRATCH/rps-$1"
}
# Alternating rounds, because other work on a shared machine moves both figures.
ROUNDS=${ROUNDS:-2}
for round in $(seq 1 "$ROUNDS"); do
    run lookout "$LOOKOUT_PORT"
    run bare "$BARE_PORT"
    awk -v a="$(cat "$SCRATCH/rps-lookout")" -v b="$(cat "$SCRATCH/rps-bare")" \
        'BEGIN {printf "round %d: lookout / bare = %.1f %%\n", '"$round"', 100 * a / b}'
done
