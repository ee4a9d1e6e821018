#!/usr/bin/env bash
# The report's site in headless Chromium: every page of RESULTS/site/ as files,
# then through `turret serve` (which must also open one recording in the rerun
# web viewer and stop cleanly on Ctrl-C). Screenshots of the index and two
# stage pages, and of the viewer, go to SHOTS (default RESULTS/site-test/).
#   tools/site-test.sh [RESULTS] [SHOTS]
# Setup once: tools/screenshot-setup.sh (chromium, node, rerun-sdk 0.36.3,
# playwright-core). Runs the `turret` binary through cargo (built --locked).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
results=$(cd "${1:-results}" && pwd)
shots=${2:-$results/site-test}
mkdir -p "$shots"

need() { command -v "$1" >/dev/null || { echo "site-test: $1 not found; run tools/screenshot-setup.sh" >&2; exit 2; }; }
need node; need rerun
[ -d "$here/node_modules/playwright-core" ] || { echo "site-test: playwright-core missing; run tools/screenshot-setup.sh" >&2; exit 2; }
[ -f "$results/site/index.html" ] || { echo "site-test: no site in $results; run turret report first" >&2; exit 2; }

rc=0
node "$here/site-test.mjs" "$results" "$shots" || rc=1

# Served: start `turret serve` on free ports, in its own process group.
cd "$here/.."
cargo build --locked -q -p turret-cli --bin turret
turret="${CARGO_TARGET_DIR:-target}/debug/turret"
log="$shots/serve.log"
setsid "$turret" serve --out "$results" >"$log" 2>&1 &
pid=$!
for _ in $(seq 1 150); do
  grep -q "Ctrl-C stops" "$log" && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.2
done
url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$log" | head -1 || true)
if [ -z "$url" ] || ! grep -q "Ctrl-C stops" "$log"; then
  echo "FAILED turret serve did not start:"; cat "$log"
  kill -- -"$pid" 2>/dev/null || true
  exit 1
fi
cat "$log"
viewer=$(grep -o 'web viewer at http://127\.0\.0\.1:[0-9]*' "$log" | grep -o '[0-9]*$' || true)
node "$here/site-test.mjs" "$results" "$shots" "$url" || rc=1

# Ctrl-C: the server exits 0, says so, and its viewer is gone.
kill -INT "$pid"
stopped=0
for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || { stopped=1; break; }; sleep 0.1; done
if [ "$stopped" = 1 ] && wait "$pid" && grep -q "^stopped" "$log"; then
  echo "ok     turret serve stopped on Ctrl-C (exit 0)"
else
  echo "FAILED turret serve did not stop cleanly on Ctrl-C"; kill -- -"$pid" 2>/dev/null || true; rc=1
fi
if [ -n "$viewer" ] && (exec 3<>"/dev/tcp/127.0.0.1/$viewer") 2>/dev/null; then
  echo "FAILED the viewer still listens on port $viewer after Ctrl-C"; rc=1
else
  echo "ok     the viewer stopped with it"
fi
echo "site-test: screenshots in $shots"
exit $rc
