#pragma once
// Real scans taken from Debian packages by scripts/fetch_scans.sh (run by scripts/setup.sh):
// urban.las, pig_points.las, oni.las, b9_training.ply (libcgal-demo) and geb079.bt
// (liboctomap-dev). $MPBENCH_SCANS_DIR overrides the directory. A missing scan fails the test
// with the command that fetches it: these tests must not pass by skipping.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace mpb::test {

inline std::string scans_dir() {
  const char* env = std::getenv("MPBENCH_SCANS_DIR");
  return env && *env ? env : "/var/cache/mpbench/scans";
}

// The path of a fetched scan; ADD_FAILURE when it is missing (callers then ASSERT on it).
inline std::string real_scan(const std::string& name) {
  const std::string path = scans_dir() + "/" + name;
  if (!std::filesystem::is_regular_file(path))
    ADD_FAILURE() << path << " is missing: run scripts/fetch_scans.sh (scripts/setup.sh does)";
  return path;
}

}  // namespace mpb::test
