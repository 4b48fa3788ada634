// The corpus of every map and number fuzz target replayed as a regression test (the spec target's
// is replayed by tests/experiment/spec_corpus_test.cpp). scripts/fuzz.sh adds what new fuzzing
// finds; this suite needs only the map area, so its sanitizer build is quick.
#include <gtest/gtest.h>

#include "fuzz/corpus_replay.hpp"
#include "fuzz_targets.hpp"

namespace mpb {
namespace {

struct Target {
  const char* name;  // the harness fuzz/<name>_fuzzer.cpp and the folder fuzz/corpus/<name>/
  void (*run)(std::string_view input);
};
const Target kTargets[] = {{"pcd", fuzz::pcd},         {"ply", fuzz::ply},
                           {"xyz", fuzz::xyz},         {"las", fuzz::las},
                           {"octomap", fuzz::octomap}, {"mpmap", fuzz::mpmap},
                           {"numbers", fuzz::numbers}};

class FuzzCorpus : public testing::TestWithParam<Target> {};

TEST_P(FuzzCorpus, EveryKeptInputRunsClean) {
  testing_support::replay_corpus(GetParam().name, GetParam().run);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mpb
