// Every file of fuzz/corpus/<target>/ -- the seeds and every input a fuzzer found -- run through
// its target as a regression test: a crash, a sanitizer report or a broken property (the target
// aborts) fails the test. scripts/fuzz.sh adds what new fuzzing finds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_targets.hpp"

namespace mpb {
namespace {

namespace fs = std::filesystem;

class FuzzCorpus : public testing::TestWithParam<std::string> {};

TEST_P(FuzzCorpus, EveryKeptInputRunsClean) {
  const fs::path dir = fs::path(MPBENCH_SOURCE_DIR) / "fuzz" / "corpus" / GetParam();
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing: every target keeps its corpus";
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    SCOPED_TRACE(entry.path().string());
    fuzz::run(GetParam().c_str(), bytes.str());
    ++files;
  }
  EXPECT_GT(files, 0u) << "no seed in " << dir;
}

std::vector<std::string> target_names() {
  std::vector<std::string> names;
  for (const auto& t : fuzz::targets()) names.push_back(t.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, testing::ValuesIn(target_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace mpb
