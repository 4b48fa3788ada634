#!/usr/bin/env bash
# Installs everything mpbench needs on Debian bookworm, idempotently: Debian packages (only the
# missing ones), then the web dashboard's npm packages from its lockfile. Used by both README
# commands, by CI and by docker/Dockerfile.
#   scripts/setup.sh [--fuzz]
# --fuzz also installs clang 14 for scripts/fuzz.sh (libFuzzer and its sanitizer runtimes). The
# sanitizer builds of scripts/test.sh need nothing extra: GCC's ASan, UBSan and TSan runtimes
# (libasan8, libubsan1, libtsan2) come with build-essential.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libompl-dev libpcl-dev liblbfgspp-dev liboctomap-dev
  libsqlite3-dev sqlite3 nlohmann-json3-dev libsimdjson-dev libcpp-httplib-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium wrk curl
  python3-optuna python3-sklearn
)
if [ "${1:-}" = --fuzz ]; then PACKAGES+=(clang-14 libclang-rt-14-dev llvm-14); fi  # libFuzzer

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm: the machine may already have them from elsewhere; only install if absent.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: Debian packages present"
fi

# Web libraries (three.js, Plotly) and playwright-core for the browser tests, pinned by the
# lockfile. Skipped when node_modules already matches the lockfile.
if [ -f web/package-lock.json ]; then
  if [ ! -f web/node_modules/.package-lock.json ] ||
     [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
    echo "setup: npm ci in web/"
    (cd web && npm ci --no-audit --no-fund --loglevel=error)
  else
    echo "setup: web/node_modules up to date"
  fi
fi

# Real scans for the map tests (LAS, PLY and OctoMap files from Debian packages; not committed).
# The server image skips them (MPBENCH_SKIP_SCANS=1 in docker/Dockerfile).
[ "${MPBENCH_SKIP_SCANS:-0}" = 1 ] || bash scripts/fetch_scans.sh
