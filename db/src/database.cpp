#include "mpbench/db/database.hpp"

#include "mpbench/db/migrations.hpp"

namespace mpb::db {

Database::Database(std::string path) : path_(std::move(path)) {
  auto c = acquire();
  migrate(*c);
  release(std::move(c));
}

std::unique_ptr<Connection> Database::acquire() {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      return c;
    }
  }
  return std::make_unique<Connection>(path_);
}

void Database::release(std::unique_ptr<Connection> c) {
  if (!c) return;
  std::lock_guard<std::mutex> lock(pool_mutex_);
  // Keep a bounded pool; extra connections from a burst are closed.
  if (idle_.size() < 32) idle_.push_back(std::move(c));
}

}  // namespace mpb::db
