#include "experiment_cache.hpp"

#include <iostream>

#include "mpbench/db/result_cache.hpp"

namespace mpb::server {

std::string experiment_answer(App& app, int64_t id, const std::string& key,
                              const std::string& version,
                              const std::function<std::string()>& compute) {
  return app.cache.get(key, version, [&] {
    if (auto stored = app.db.read(
            [&](db::Connection& c) { return db::find_cached_result(c, id, key, version); }))
      return std::move(*stored);
    std::string body = compute();
    // Best effort: an answer that cannot be stored (the file is read-only, the disk is full) is
    // still the answer; the next server computes it again.
    try {
      app.db.write([&](db::Connection& c) { db::store_cached_result(c, id, key, version, body); });
    } catch (const db::DbError& e) {
      std::cerr << "mpbench serve: answer '" << key << "' not stored: " << e.what() << "\n";
    }
    return body;
  });
}

std::shared_ptr<const std::string> stored_experiment_answer(App& app, int64_t id,
                                                            const std::string& key,
                                                            const std::string& version) {
  if (auto hit = app.cache.peek(key, version)) return hit;
  auto stored =
      app.db.read([&](db::Connection& c) { return db::find_cached_result(c, id, key, version); });
  if (!stored) return nullptr;
  return std::make_shared<const std::string>(std::move(*stored));
}

}  // namespace mpb::server
