#!/bin/sh
# tests/browser/run.sh BUILD_DIR
# The dashboard's browser test: installs what is missing (Debian's chromium when we are
# root, playwright-core from package-lock.json), then runs tests/browser/dashboard.test.mjs
# against BUILD_DIR/lookout and leaves BUILD_DIR/dashboard-{desktop,phone}.png behind.
# Exit 77 (skipped) when Chromium or Node cannot be had here.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: tests/browser/run.sh BUILD_DIR}
build=$(cd "$build" && pwd)

if [ ! -x /usr/bin/chromium ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "browser test: installing Debian's chromium" >&2
        DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium >&2 ||
            { apt-get update >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium >&2; }
    else
        echo "browser test skipped: /usr/bin/chromium is missing (apt-get install chromium as root)" >&2
        exit 77
    fi
fi
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "browser test skipped: node and npm are needed (apt-get install nodejs npm)" >&2
    exit 77
fi
if [ ! -d "$here/node_modules/playwright-core" ]; then
    echo "browser test: npm ci in tests/browser" >&2
    (cd "$here" && npm ci --no-audit --no-fund >&2)
fi

cd "$here"
LOOKOUT_BINARY=${LOOKOUT_BINARY:-$build/lookout} LOOKOUT_SCREENSHOT_DIR=${LOOKOUT_SCREENSHOT_DIR:-$build} \
    exec node --test dashboard.test.mjs
