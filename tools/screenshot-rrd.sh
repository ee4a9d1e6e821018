#!/usr/bin/env bash
# Screenshots rerun recordings in the 0.36 web viewer, headless, as a reviewer
# without a display would see them.
#   tools/screenshot-rrd.sh STAGE [OUT.png]   one stage's results/<stage>/<stage>.rrd
#   tools/screenshot-rrd.sh --all [RESULTS]   every stage's recording, to
#                                             RESULTS/<stage>/screenshot.png
# Exit non-zero when a recording is missing, the viewer logged an error about
# it (see OUT.log beside each screenshot) or the server could not decode it
# (OUT.serve.log). Setup once: tools/screenshot-setup.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
results=${RESULTS:-results}

need() { command -v "$1" >/dev/null || { echo "screenshot-rrd: $1 not found; run tools/screenshot-setup.sh" >&2; exit 2; }; }
need rerun; need node
[ -d "$here/node_modules/playwright-core" ] || { echo "screenshot-rrd: playwright-core missing; run tools/screenshot-setup.sh" >&2; exit 2; }
case "$(rerun --version 2>/dev/null)" in
  *0.36.3*) ;;
  *) echo "screenshot-rrd: needs rerun 0.36.3 (the SDK the recordings are written with); run tools/screenshot-setup.sh" >&2; exit 2 ;;
esac

# shot RRD OUT: serves RRD and screenshots the viewer; returns the page's verdict.
shot() {
  local rrd=$1 out=$2
  [ -f "$rrd" ] || { echo "screenshot-rrd: no recording $rrd" >&2; return 1; }
  local port=$((9100 + RANDOM % 500)); local grpc=$((port + 1000))
  # Own process group, so the viewer and its children all stop with it.
  setsid rerun --serve-web --web-viewer-port "$port" --port "$grpc" "$rrd" >"${out%.png}.serve.log" 2>&1 &
  local pid=$!
  sleep 4
  local rc=0
  node "$here/screenshot-rrd.mjs" \
    "http://127.0.0.1:$port/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A$grpc%2Fproxy" \
    "$out" "${WAIT_MS:-15000}" || rc=$?
  kill -- -"$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  # The server decodes the file: a recording it cannot read shows up there.
  local serve_errors
  serve_errors=$(grep -a "ERROR" "${out%.png}.serve.log" | sed 's/\x1b\[[0-9;]*m//g' || true)
  if [ -n "$serve_errors" ]; then echo "$serve_errors" >&2; rc=3; fi
  return $rc
}

if [ "${1:-}" = "--all" ]; then
  results=${2:-$results}
  failed=0; count=0
  for rrd in "$results"/*/*.rrd; do
    [ -e "$rrd" ] || { echo "screenshot-rrd: no recordings under $results/" >&2; exit 1; }
    stage=$(basename "$(dirname "$rrd")"); out="$results/$stage/screenshot.png"
    count=$((count + 1))
    if shot "$rrd" "$out"; then echo "ok     $stage -> $out"
    else echo "FAILED $stage (see ${out%.png}.log)"; failed=$((failed + 1)); fi
  done
  echo "screenshot-rrd: $count recordings, $failed with viewer errors"
  [ "$failed" -eq 0 ]
else
  stage=${1:?usage: tools/screenshot-rrd.sh STAGE [OUT.png] | --all [RESULTS]}
  out=${2:-$results/$stage/screenshot.png}
  shot "$results/$stage/$stage.rrd" "$out"
  echo "wrote $out"
fi
