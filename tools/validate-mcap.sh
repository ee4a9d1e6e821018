#!/usr/bin/env bash
# Checks that the MCAP logs' foxglove.* messages validate against the official
# JSON schemas (npm @foxglove/schemas, with @mcap/core and ajv, all pinned in
# tools/package.json). Installs node and npm with apt-get (as root) and the
# npm packages into tools/node_modules when they are missing.
#   tools/validate-mcap.sh                 # results/attack-sim/*.mcap
#   tools/validate-mcap.sh FILE.mcap ...   # the given files
# Exit 0 when every file has foxglove messages and all are valid.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
apt_missing=()
command -v node >/dev/null || apt_missing+=(nodejs)
command -v npm >/dev/null || apt_missing+=(npm)
if [ ${#apt_missing[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${apt_missing[@]}"
fi
for pkg in @foxglove/schemas @mcap/core ajv; do
  if [ ! -d "$here/node_modules/$pkg" ]; then
    npm install --prefix "$here" --no-audit --no-fund --silent
    break
  fi
done
if [ $# -eq 0 ]; then
  shopt -s nullglob
  set -- "$here"/../results/attack-sim/*.mcap
  if [ $# -eq 0 ]; then
    echo "validate-mcap: no results/attack-sim/*.mcap; run cargo reproduce first, or name the files" >&2
    exit 2
  fi
fi
exec node "$here/validate-mcap.mjs" "$@"
