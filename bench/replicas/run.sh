#!/usr/bin/env bash
# Plans per minute through 1, 2 and 3 replicas on one PostgreSQL, beside one replica on
# SQLite, medians of several interleaved runs (bench/replicas/run_replicas.py).
#
# usage: bench/replicas/run.sh [--runs 3] [--plans 18] [--workers 2] [--replicas 1,2,3]
# (LOOKOUT=path/to/lookout to use another binary than build/lookout)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec python3 "$here/run_replicas.py" "${LOOKOUT:-$here/../../build/lookout}" "$@"
