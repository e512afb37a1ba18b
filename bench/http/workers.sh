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
    for plan in "${plans[@]}"; do
        doc=$(curl -s "http://127.0.0.1:$port$plan")
        printf '  %s  started %s  finished %s\n' "$plan" \
            "$(echo "$doc" | grep -o '"started_at":"[^"]*"' | cut -d'"' -f4 | cut -c12-)" \
            "$(echo "$doc" | grep -o '"finished_at":"[^"]*"' | cut -d'"' -f4 | cut -c12-)"
    done
done
# Two CPU-bound processes side by side, as a measure of how many cores this machine
# really gives (other work on it, hypervisor limits).
one_start=$(date +%s.%N)
"$LOOKOUT" solve "$FOREST_FILE" --algorithm memetic --generations 400 > /dev/null
one_end=$(date +%s.%N)
"$LOOKOUT" solve "$FOREST_FILE" --algorithm memetic --generations 400 > /dev/null &
side=$!
"$LOOKOUT" solve "$FOREST_FILE" --algorithm memetic --generations 400 > /dev/null
wait "$side"
two_end=$(date +%s.%N)
awk -v a="$one_start" -v b="$one_end" -v c="$two_end" \
    'BEGIN {printf "reference: one lookout solve %.2f s, two side by side %.2f s (2 free cores: about the same)\n", b - a, c - b}'
