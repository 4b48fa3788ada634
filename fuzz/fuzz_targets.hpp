#pragma once
// The fuzz targets: each feeds one input to a parser the server or CLI exposes, with small
// admission limits, and checks the properties every input must keep (a refusal is an Error with a
// message; what parses round-trips; no count exceeds its limit). A broken property aborts, so
// libFuzzer reports it like a crash. The same functions replay fuzz/corpus/<name>/ in the
// GoogleTest suite tests/fuzz/, so every input a fuzzer found stays a regression test.
#include <string_view>
#include <vector>

namespace mpb::fuzz {

struct Target {
  const char* name;  // also the corpus folder and the harness: fuzz/<name>_fuzzer.cpp
  void (*run)(std::string_view input);
};

const std::vector<Target>& targets();
// The target called `name`; aborts for an unknown name (a harness built against a stale list).
void run(const char* name, std::string_view input);

}  // namespace mpb::fuzz
