// The spec fuzz target's corpus (fuzz/corpus/spec/) replayed as a regression test: every kept spec
// parses or is refused with a message, and a parsed spec's canonical form is a fixed point.
#include <gtest/gtest.h>

#include "fuzz/corpus_replay.hpp"
#include "fuzz_targets.hpp"

namespace mpb {
namespace {

TEST(SpecCorpus, EveryKeptSpecRunsClean) {
  testing_support::replay_corpus("spec", fuzz::spec);
}

}  // namespace
}  // namespace mpb
