#!/usr/bin/env bash
# Two workers really run two plans at once: wall time of 4 equal plans (same forest,
# algorithm, budget and seed) with --workers 1 and with --workers 2.
#
# usage: bench/http/workers.sh [FOREST.json] [PLAN_REQUEST_JSON]
# (LOOKOUT=path/to/lookout to use another binary than build/lookout)
set -euo pipefail
source "$(dirname "$0")/common.sh"

FOREST_FILE=${1:-$ROOT/bench/instances/scale200-s01.json}
REQUEST=${2:-'{"algorithm": "memetic", "seed": 1, "generations": 400}'}
echo "forest: $(basename "$FOREST_FILE")  request: $REQUEST  cores: $(nproc)"
port=18600
for workers in 1 2; do
    port=$((port + 1))
    start_lookout "$port" "$workers"
    forest=$(create_forest "$port" "$FOREST_FILE")
    start=$(date +%s.%N)
    plans=()
    for _ in 1 2 3 4; do plans+=("$(submit_plan "$port" "$forest" "$REQUEST")"); done
    for plan in "${plans[@]}"; do wait_plan "$port" "$plan"; done
    end=$(date +%s.%N)
    totals=$(for plan in "${plans[@]}"; do
        curl -s "http://127.0.0.1:$port$plan" | grep -o '"total_km":[0-9.]*' | tail -1; done | sort -u | tr '\n' ' ')
    printf 'workers=%d  4 plans in %.2f s  (distinct results: %s)\n' "$workers" "$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')" "$totals"
done
