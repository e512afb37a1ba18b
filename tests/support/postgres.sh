#!/usr/bin/env bash
# A throw-away PostgreSQL server for the tests, from Debian's postgresql package.
#   postgres.sh start DIR   initdb in DIR/data, start on a free loopback port, write the
#                           admin URL (postgresql://postgres@127.0.0.1:PORT/postgres) to
#                           DIR/url and print it
#   postgres.sh stop DIR    stop that server (immediate) and delete DIR
#   postgres.sh restart DIR stop and start the same cluster on the same port (data kept)
#   postgres.sh halt DIR    stop it, keeping DIR for a later restart
# As root the server runs as the postgres user (PostgreSQL refuses to run as root).
# fsync is off: the tests need a real server, not durability across power loss. Commits
# stay synchronous: tests kill the server (halt, restart: an immediate stop) and must
# find every acknowledged commit afterwards, as on a production server.
set -euo pipefail
action=${1:?usage: postgres.sh start|stop|restart|halt DIR}
dir=${2:?usage: postgres.sh start|stop|restart|halt DIR}

bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
if [ -z "$bindir" ] || [ ! -x "$bindir/initdb" ]; then
    echo "postgres.sh: PostgreSQL server binaries not found (Debian package postgresql)" >&2
    exit 1
fi

as_owner() {
    if [ "$(id -u)" -eq 0 ]; then
        runuser -u postgres -- "$@"
    else
        "$@"
    fi
}

free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# The cluster's own directory: DIR itself, or (when the postgres user cannot reach DIR,
# e.g. under a private home) a directory in /tmp that DIR/cluster names.
cluster() { cat "$dir/cluster"; }

start_server() {
    local port data
    port=$(cat "$dir/port")
    data=$(cluster)
    as_owner "$bindir/pg_ctl" -D "$data/data" -l "$data/server.log" -w -t 60 \
        -o "-c listen_addresses=127.0.0.1 -p $port -k $data/socket -c fsync=off -c full_page_writes=off -c max_connections=300" \
        start >/dev/null
}

stop_server() {
    [ -f "$dir/cluster" ] && [ -f "$(cluster)/data/postmaster.pid" ] || return 0
    as_owner "$bindir/pg_ctl" -D "$(cluster)/data" -m immediate -w -t 60 stop >/dev/null 2>&1 || true
}

remove_cluster() {
    [ -f "$dir/cluster" ] || return 0
    local data
    data=$(cluster)
    [ "$data" != "$dir" ] && rm -rf "$data"
    rm -rf "$dir"
}

case "$action" in
start)
    stop_server 2>/dev/null || true
    remove_cluster
    mkdir -p "$dir"
    data=$dir
    if [ "$(id -u)" -eq 0 ]; then
        chown postgres: "$dir"
        runuser -u postgres -- test -w "$dir" || { data=$(mktemp -d /tmp/lookout-pg.XXXXXX); chown postgres: "$data"; }
    fi
    echo "$data" >"$dir/cluster"
    as_owner mkdir -p "$data/socket"
    as_owner "$bindir/initdb" -D "$data/data" -U postgres --auth=trust -E UTF8 --locale=C.UTF-8 --no-sync >"$dir/initdb.log" 2>&1 ||
        { cat "$dir/initdb.log" >&2; exit 1; }
    free_port >"$dir/port"
    start_server || { cat "$data/server.log" >&2; exit 1; }
    echo "postgresql://postgres@127.0.0.1:$(cat "$dir/port")/postgres" | tee "$dir/url"
    ;;
restart)
    stop_server
    start_server || { cat "$(cluster)/server.log" >&2; exit 1; }
    ;;
halt)
    stop_server
    ;;
stop)
    stop_server
    remove_cluster
    ;;
*)
    echo "postgres.sh: unknown action $action" >&2
    exit 2
    ;;
esac
