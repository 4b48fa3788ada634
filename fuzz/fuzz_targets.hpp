#pragma once
// The fuzz targets: each feeds one input to a parser the server or CLI exposes, with small
// admission limits, and checks the properties every input must keep (a refusal is an Error with a
// message; what parses round-trips; no count exceeds its limit). A broken property aborts, so
// libFuzzer reports it like a crash. The harnesses fuzz/<name>_fuzzer.cpp call them, and
// tests/fuzz replays fuzz/corpus/<name>/ through them, so every input a fuzzer found stays a
// regression test.
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"

namespace mpb::fuzz {

// fuzz_map_targets.cpp (library mpbench_fuzz_maps: maps and core only)
void pcd(std::string_view input);  // the upload path: read, admit, rasterise, ECS
void ply(std::string_view input);
void xyz(std::string_view input);
void las(std::string_view input);      // header and points, then the upload path
void octomap(std::string_view input);  // as .bt and as .ot: leaves within the limits
void mpmap(std::string_view input);    // decode; encode(decode(x)) decodes to the same map
void numbers(std::string_view input);  // the strict number grammar against strtod
// fuzz_spec_target.cpp (library mpbench_fuzz_spec: the whole engine)
void spec(std::string_view input);  // parse; the canonical form is a fixed point

// Shared by the targets.
// The rest of the upload path for points already read: environment, admission, raster, ECS.
void rasterize_cloud(std::vector<Eigen::Vector3d> points, const AdmissionLimits& l);
AdmissionLimits limits();                   // small: no input costs more than a few MB or ms
void check(bool ok, const char* property);  // aborts, naming the property, when !ok
void check_error(const Error& e);           // a refusal has a code and a message

}  // namespace mpb::fuzz
