#pragma once
// The results database: one SQLite file, opened once per process, migrated on open. Hands out
// pooled connections so HTTP readers run in parallel with the single writer (WAL mode).
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

class Database {
 public:
  // Opens or creates `path` and applies every pending migration.
  explicit Database(std::string path);

  const std::string& path() const { return path_; }

  // Runs f(Connection&) on a pooled connection; for queries.
  template <typename F>
  auto read(F&& f) {
    Lease lease(*this);
    return f(*lease.connection);
  }

  // Runs f(Connection&) inside one BEGIN IMMEDIATE transaction, committed when f returns and
  // rolled back when it throws. Writers of this process queue on a mutex instead of spinning
  // on SQLite's busy handler.
  template <typename F>
  auto write(F&& f) {
    std::lock_guard<std::mutex> lock(write_mutex_);
    Lease lease(*this);
    Transaction tx(*lease.connection);
    if constexpr (std::is_void_v<decltype(f(*lease.connection))>) {
      f(*lease.connection);
      tx.commit();
    } else {
      auto result = f(*lease.connection);
      tx.commit();
      return result;
    }
  }

 private:
  struct Lease {
    explicit Lease(Database& db) : db(db), connection(db.acquire()) {}
    ~Lease() { db.release(std::move(connection)); }
    Database& db;
    std::unique_ptr<Connection> connection;
  };
  std::unique_ptr<Connection> acquire();
  void release(std::unique_ptr<Connection> c);

  std::string path_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
  std::mutex write_mutex_;
};

}  // namespace mpb::db
