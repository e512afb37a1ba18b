# Shared by bench/http/*.sh: start and stop a `lookout serve` on a scratch database and
# talk to it with curl. Sourced, not run.

HTTP_BENCH_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HTTP_BENCH_DIR/../.." && pwd)
LOOKOUT=${LOOKOUT:-$ROOT/build/lookout}
SCRATCH=$(mktemp -d)
SERVER_PIDS=()

POSTGRES_DIR=""

cleanup() {
    local status=$?
    for pid in "${SERVER_PIDS[@]}"; do kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null || true; done
    [ -n "$POSTGRES_DIR" ] && "$ROOT/tests/support/postgres.sh" stop "$POSTGRES_DIR" || true
    rm -rf "$SCRATCH"
    exit "$status"
}
trap cleanup EXIT

wait_for_port() {  # PORT: until something answers there
    for _ in $(seq 1 200); do
        curl -s -o /dev/null "http://127.0.0.1:$1/" && return 0
        sleep 0.05
    done
    echo "nothing listens on port $1" >&2
    return 1
}

start_lookout() {  # PORT WORKERS [DATABASE]: a server on DATABASE (default: a fresh SQLite file); log in $SCRATCH
    "$LOOKOUT" serve --port "$1" --workers "$2" --db "${3:-$SCRATCH/lookout-$1.db}" > "$SCRATCH/lookout-$1.log" 2>&1 &
    SERVER_PIDS+=($!)
    wait_for_port "$1"
}

location() {  # curl arguments...: the Location header of the answer
    curl -s -D - -o /dev/null "$@" | tr -d '\r' | sed -n 's/^Location: //p'
}

create_forest() {  # PORT FILE: prints /v1/forests/{id}
    location -H 'Content-Type: application/json' --data-binary "@$2" "http://127.0.0.1:$1/v1/forests"
}

submit_plan() {  # PORT FOREST_PATH REQUEST_JSON: prints /v1/plans/{id}
    location -H 'Content-Type: application/json' -d "$3" "http://127.0.0.1:$1$2/plans"
}

wait_plan() {  # PORT PLAN_PATH: until the plan has finished
    until curl -s "http://127.0.0.1:$1$2" | grep -qE '"status":"(succeeded|failed|cancelled)"'; do sleep 0.05; done
}

start_postgres() {  # sets POSTGRES_URL: a fresh database on a throw-away cluster, stopped on exit
    POSTGRES_DIR=$SCRATCH/postgres
    local admin
    admin=$("$ROOT/tests/support/postgres.sh" start "$POSTGRES_DIR" | tail -n 1)
    psql -X -q "$admin" -c 'CREATE DATABASE lookout_bench' >/dev/null
    POSTGRES_URL="${admin%/*}/lookout_bench"
}
