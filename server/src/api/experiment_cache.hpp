#pragma once
// Answers computed from one experiment's trials (summary, paper comparison, plot aggregates):
// from the server's memory, else from the database (result_cache.hpp: stored by this or an
// earlier server at the same results version), else computed and stored in both. A fresh server
// on a lab database thus reads a million trials once per experiment version, not once per start.
#include <functional>
#include <memory>
#include <string>

#include "app.hpp"

namespace mpb::server {

// The body for `key` of experiment `id` at `version` (experiment_version).
std::string experiment_answer(App& app, int64_t id, const std::string& key,
                              const std::string& version,
                              const std::function<std::string()>& compute);

// The body for `key` if it is at hand (memory or database) at `version`, without computing it.
std::shared_ptr<const std::string> stored_experiment_answer(App& app, int64_t id,
                                                            const std::string& key,
                                                            const std::string& version);

}  // namespace mpb::server
