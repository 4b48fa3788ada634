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

struct Target {
  const char* name;  // the harness fuzz/<name>_fuzzer.cpp and the folder fuzz/corpus/<name>/
  void (*run)(std::string_view input);
};
const Target kTargets[] = {{"pcd", fuzz::pcd},   {"ply", fuzz::ply},
                           {"xyz", fuzz::xyz},   {"mpmap", fuzz::mpmap},
                           {"spec", fuzz::spec}, {"numbers", fuzz::numbers}};

class FuzzCorpus : public testing::TestWithParam<Target> {};

TEST_P(FuzzCorpus, EveryKeptInputRunsClean) {
  const fs::path dir = fs::path(MPBENCH_SOURCE_DIR) / "fuzz" / "corpus" / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing: every target keeps its corpus";
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    SCOPED_TRACE(entry.path().string());
    GetParam().run(bytes.str());
    ++files;
  }
  EXPECT_GT(files, 0u) << "no seed in " << dir;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mpb
