#!/usr/bin/env bash
# Real scans that no one here made, for the map tests and benchmarks, taken from Debian packages
# (nothing large is committed):
#   urban.las, pig_points.las, oni.las, b9_training.ply  from libcgal-demo (CGAL's example data:
#       urban.las is an airborne LiDAR tile in UTM coordinates, b9_training.ply an aerial scan)
#   geb079.bt  from liboctomap-dev (OctoMap's example: a building of the University of Freiburg)
# Usage: scripts/fetch_scans.sh [DIR]   (default $MPBENCH_SCANS_DIR or /var/cache/mpbench/scans)
# Idempotent: files already present are kept.
set -euo pipefail
dir="${1:-${MPBENCH_SCANS_DIR:-/var/cache/mpbench/scans}}"
mkdir -p "$dir"
want=(urban.las pig_points.las oni.las b9_training.ply geb079.bt)
missing=0
for f in "${want[@]}"; do [ -s "$dir/$f" ] || missing=1; done
if [ "$missing" = 0 ]; then
  echo "fetch_scans: scans present in $dir"
  exit 0
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
if [ ! -s "$dir/urban.las" ] || [ ! -s "$dir/pig_points.las" ] || [ ! -s "$dir/oni.las" ] ||
   [ ! -s "$dir/b9_training.ply" ]; then
  apt-get download libcgal-demo >/dev/null 2>&1 || { apt-get update -qq && apt-get download libcgal-demo; }
  dpkg-deb -x libcgal-demo_*.deb x
  docs=x/usr/share/doc/libcgal-demo
  tar -xzf "$docs/examples.tar.gz" examples/Point_set_processing_3/data/urban.las \
    examples/Point_set_processing_3/data/pig_points.las
  tar -xzf "$docs/demo.tar.gz" demo/Polyhedron/testing/data/oni.las
  tar -xzf "$docs/data.tar.gz" data/points_3/b9_training.ply
  cp examples/Point_set_processing_3/data/urban.las examples/Point_set_processing_3/data/pig_points.las \
    demo/Polyhedron/testing/data/oni.las data/points_3/b9_training.ply "$dir/"
fi
if [ ! -s "$dir/geb079.bt" ]; then
  installed=/usr/share/doc/liboctomap-dev/examples/data/geb079.bt
  if [ -s "$installed" ]; then
    cp "$installed" "$dir/"
  else  # images that leave /usr/share/doc out: take it from the package itself
    apt-get download liboctomap-dev >/dev/null 2>&1 || { apt-get update -qq && apt-get download liboctomap-dev; }
    dpkg-deb -x liboctomap-dev_*.deb o
    cp o/usr/share/doc/liboctomap-dev/examples/data/geb079.bt "$dir/"
  fi
fi
echo "fetch_scans: $(ls "$dir" | tr '\n' ' ')in $dir"
