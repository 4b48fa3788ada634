#pragma once
// Runs every file of fuzz/corpus/<name>/ -- the seeds and every input a fuzzer found -- through
// its target: a crash, a sanitizer report or a broken property (the target aborts) fails the
// test. Used by tests/fuzz (map and number targets) and tests/experiment (the spec target).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

namespace mpb::testing_support {

inline void replay_corpus(const char* name, void (*run)(std::string_view input)) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(MPBENCH_SOURCE_DIR) / "fuzz" / "corpus" / name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing: every target keeps its corpus";
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    SCOPED_TRACE(entry.path().string());
    run(bytes.str());
    ++files;
  }
  EXPECT_GT(files, 0u) << "no seed in " << dir;
}

}  // namespace mpb::testing_support
