#!/usr/bin/env bash
# Builds a synthetic results database (2,000 maps, 20,000 trials by default) for benchmarks and
# dashboard work:  scripts/make_fixture_db.sh DB [MAPS] [TRIALS]
# Needs a built mpbench (MPBENCH=path, else build/mpbench or build-server/mpbench).
set -euo pipefail
cd "$(dirname "$0")/.."
db=${1:?usage: scripts/make_fixture_db.sh DB [MAPS] [TRIALS]}
maps=${2:-2000}
trials=${3:-20000}
bin=${MPBENCH:-}
# The first build that has the fixture command (build trees may lag behind the sources).
for candidate in build/mpbench build-server/mpbench; do
  if [ -z "$bin" ] && [ -x "$candidate" ] && "$candidate" help | grep -q fixture; then
    bin=$candidate
  fi
done
[ -n "$bin" ] || { echo "make_fixture_db: build mpbench first (scripts/build.sh)" >&2; exit 1; }
rm -f "$db" "$db-wal" "$db-shm"
"$bin" fixture --db "$db" --maps "$maps" --trials "$trials"
