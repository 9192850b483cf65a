#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs dexplan's pinned web dependencies (third_party/web/package-lock.json) with npm:
# three.js, which the plan viewer inlines into every HTML file it writes (the build embeds it
# into the dexplan binary), and playwright-core, which drives Debian's chromium in the browser
# test. No browser is downloaded. Idempotent; called by scripts/setup.sh.
set -euo pipefail

web_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../third_party/web" && pwd)"
if ! command -v npm >/dev/null 2>&1; then
  echo "setup_web.sh: npm not found; install Node.js 20 with npm, then run this again" >&2
  exit 1
fi
three="$web_dir/node_modules/three/package.json"
playwright="$web_dir/node_modules/playwright-core/package.json"
if [ -f "$three" ] && [ -f "$playwright" ] &&
   [ "$(node -p "require('$three').version")" = "$(node -p "require('$web_dir/package.json').dependencies.three")" ] &&
   [ "$(node -p "require('$playwright').version")" = "$(node -p "require('$web_dir/package.json').devDependencies['playwright-core']")" ]; then
  echo "setup_web.sh: three.js and playwright-core are installed"
  exit 0
fi
echo "setup_web.sh: npm ci in $web_dir"
# PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: playwright-core downloads nothing, but say it anyway.
(cd "$web_dir" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
echo "setup_web.sh: done"
