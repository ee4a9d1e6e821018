#!/usr/bin/env bash
# Installs SPLAT! (Debian package `splat`), the RF / line-of-sight tool the
# terrain-masking stage cross-checks its viewshed against. Idempotent: does
# nothing when `splat` is already on PATH. Needs root (apt-get).
set -euo pipefail

if command -v splat >/dev/null 2>&1; then
    echo "splat already installed: $(command -v splat)"
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "error: splat is missing and installing it needs root (apt-get install splat)" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
# Another session may hold the dpkg lock; wait for it rather than fail.
apt-get -o DPkg::Lock::Timeout=600 update -qq
apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends splat
command -v splat
