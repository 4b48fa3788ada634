#pragma once
// Back-ends by name; one line per back-end in registry.cpp.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/backend/backend.hpp"
#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"

namespace mpb {

// The built-in back-ends.
std::vector<std::string> backend_names();
// The built-in ones, then the operator's external back-ends (backend/external.hpp).
std::vector<std::string> known_backend_names();
Result<ParamSpecs> backend_params(const std::string& name);
Result<std::unique_ptr<BackEnd>> make_backend(const std::string& name,
                                              const nlohmann::json& params = nullptr);

}  // namespace mpb
