#!/usr/bin/env bash
# Serves results/<stage>/<stage>.rrd with the rerun web viewer and screenshots it.
# Usage: tools/screenshot-rrd.sh STAGE [OUT.png]   (needs rerun-sdk==0.36.3, chromium, playwright-core)
set -euo pipefail
stage=$1; out=${2:-results/$stage/screenshot.png}
rrd="results/$stage/$stage.rrd"
port=$((9100 + RANDOM % 500))
grpc=$((port + 1000))
# Own process group, so the viewer and its children all stop with the script.
setsid rerun --serve-web --web-viewer-port "$port" --port "$grpc" "$rrd" >/tmp/rerun-serve.log 2>&1 &
pid=$!
trap 'kill -- -$pid 2>/dev/null' EXIT
sleep 4
node "$(dirname "$0")/screenshot-rrd.mjs" "http://127.0.0.1:$port/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A$grpc%2Fproxy" "$out" "${WAIT_MS:-15000}"
echo "wrote $out"
