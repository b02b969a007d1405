#!/usr/bin/env bash
# What the browser tests of formation view's page need, for the tests only: Debian's
# Chromium, Node.js, and playwright-core from the npm registry at the version
# tests/view/package-lock.json pins (into tests/view/node_modules). README's test command
# runs this first; without it, the test view.browser reports itself skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
install() { apt-get install -y "$@" > /dev/null || { apt-get update > /dev/null && apt-get install -y "$@" > /dev/null; }; }
command -v chromium > /dev/null || install chromium
{ command -v node > /dev/null && command -v npm > /dev/null; } || install nodejs npm
npm ci --prefix tests/view --no-audit --no-fund --loglevel=error
echo "browser tests: $(chromium --version 2>/dev/null | head -1), node $(node --version), playwright-core $(node -p "require('./tests/view/node_modules/playwright-core/package.json').version")"
