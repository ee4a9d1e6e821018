#!/usr/bin/env bash
# Installs what tools/screenshot-rrd.sh needs, each from its own registry:
# Debian's chromium and node (apt-get, as root), the rerun 0.36.3 viewer
# (pip, rerun-sdk, through tools/viewer-setup.sh), and playwright-core pinned
# in tools/package.json (npm). tools/site-test.sh needs the same.
# Idempotent: installs only what is missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
apt_missing=()
command -v chromium >/dev/null || apt_missing+=(chromium)
command -v node >/dev/null || apt_missing+=(nodejs)
command -v npm >/dev/null || apt_missing+=(npm)
if [ ${#apt_missing[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${apt_missing[@]}"
fi
"$here/viewer-setup.sh" >/dev/null
npm install --prefix "$here" --no-audit --no-fund --silent
echo "screenshot-setup: chromium $(chromium --version 2>/dev/null | awk '{print $2}'), $(rerun --version | head -1), playwright-core $(node -p "require('$here/node_modules/playwright-core/package.json').version")"
