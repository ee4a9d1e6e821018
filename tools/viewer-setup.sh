#!/usr/bin/env bash
# Installs the rerun 0.36.3 viewer (pip's rerun-sdk, the release the
# recordings are written with) when `rerun --version` is not already 0.36.3.
# `turret serve` runs it as the in-browser viewer (`rerun --serve-web`);
# `rerun FILE.rrd` opens a recording on the desktop. Idempotent.
set -euo pipefail
case "$(rerun --version 2>/dev/null)" in
  *0.36.3*) ;;
  *) python3 -m pip install -q rerun-sdk==0.36.3 ;;
esac
# pyenv and similar shims learn of a new executable only when asked.
command -v pyenv >/dev/null && pyenv rehash 2>/dev/null || true
echo "viewer-setup: $(rerun --version | head -1)"
