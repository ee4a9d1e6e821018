#!/usr/bin/env bash
# Checks that `cargo reproduce` and `cargo test --workspace` share one build.
#
# Cargo unifies features over the packages a command builds, so a dev-dependency
# that switches on a feature of a shared crate (say rustix's `fs`) makes the test
# build compile that crate, and everything above it (polars, rerun), a second
# time. Two checks:
#   tools/check-one-build.sh features   every crate both builds use has the same
#                                       features in both (static, seconds)
#   tools/check-one-build.sh fresh      after a test build, the reproduce build
#                                       compiles no crate from the registry
# Exit 1 names the crates that diverge.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-features}

features_of() { # one line per crate: "name version features"
  cargo tree --locked "$@" -f '{p} {f}' --prefix none 2>/dev/null |
    sed -e 's/ (\*)//' -e 's/ (proc-macro)//' -e 's/ (\/[^)]*)//' |
    awk '{ f = (NF >= 3) ? $NF : ""; print $1, $2, f }' | sort -u
}

case "$mode" in
features)
  run=$(mktemp); test=$(mktemp); trap 'rm -f "$run" "$test"' EXIT
  features_of -p turret-cli -e normal,build >"$run"
  features_of --workspace -e normal,build,dev >"$test"
  # A crate built for both host (build scripts, proc macros) and target has two
  # lines; compare the set of lines per crate, "|"-joined in sorted order.
  per_crate() { awk '{ k = $1 "@" $2; v[k] = (k in v) ? v[k] "|" $3 : $3 } END { for (k in v) print k, v[k] }' "$1" | sort; }
  split=$(join -j1 <(per_crate "$run") <(per_crate "$test") | awk '$2 != $3')
  if [ -n "$split" ]; then
    echo "check-one-build: these crates get other features in the test build than in cargo reproduce:"
    # A side with no features for one of its two builds starts or ends in "|".
    echo "$split" | awk '{ for (i = 2; i <= 3; i++) gsub(/^\||\|$/, "", $i)
                           printf "  %s: reproduce [%s], test [%s]\n", $1, $2, $3 }'
    echo "Pin the features in [workspace.dependencies] (or make the dev-dependency a normal one)."
    exit 1
  fi
  echo "check-one-build: features agree ($(wc -l <"$run") crates in the reproduce build)"
  ;;
fresh)
  log=$(mktemp); trap 'rm -f "$log"' EXIT
  cargo build --locked -p turret-cli --bin turret --message-format=json >"$log"
  rebuilt=$(grep '"reason":"compiler-artifact"' "$log" | grep '"fresh":false' |
    grep -o '"package_id":"registry+[^"]*"' | sed 's/.*#//; s/"$//' | sort -u || true)
  if [ -n "$rebuilt" ]; then
    echo "check-one-build: cargo reproduce recompiled registry crates after cargo test:"
    echo "$rebuilt" | sed 's/^/  /'
    exit 1
  fi
  echo "check-one-build: cargo reproduce reused every registry crate of the test build"
  ;;
*) echo "usage: tools/check-one-build.sh features|fresh" >&2; exit 2 ;;
esac
