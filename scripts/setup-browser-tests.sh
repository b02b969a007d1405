#!/usr/bin/env bash
# What the Node tests need, for the tests only: Debian's Chromium and Node.js; from the npm
# registry, at the versions the lock files pin, playwright-core for formation view's page
# (tests/view/node_modules) and @mcap/core, fzstd, ajv and @foxglove/schemas to read the
# MCAP logs (tests/mcap/node_modules). README's test command runs this first; without it,
# the tests view.browser and mcap.reader report themselves skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
install() { apt-get install -y "$@" > /dev/null || { apt-get update > /dev/null && apt-get install -y "$@" > /dev/null; }; }
command -v chromium > /dev/null || install chromium
{ command -v node > /dev/null && command -v npm > /dev/null; } || install nodejs npm
npm ci --prefix tests/view --no-audit --no-fund --loglevel=error
npm ci --prefix tests/mcap --no-audit --no-fund --loglevel=error
echo "browser tests: $(chromium --version 2>/dev/null | head -1), node $(node --version), playwright-core $(node -p "require('./tests/view/node_modules/playwright-core/package.json').version")"
