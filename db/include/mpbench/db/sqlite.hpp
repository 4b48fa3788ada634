#pragma once
// A thin RAII layer over the SQLite C API: a Connection, a prepared Statement and a
// Transaction. Every query in db/ goes through Statement, so values are always bound, never
// pasted into SQL text. SQLite failures are programmer or environment errors here (a broken
// schema, a full disk), so they throw DbError; the HTTP layer turns that into a 500.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace mpb::db {

struct DbError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Connection {
 public:
  // Opens (creating if needed) with WAL journaling, foreign keys on and a busy timeout, so
  // several connections (and processes) can share one file.
  explicit Connection(const std::string& path);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // For fixed, parameter-free SQL only (migrations, BEGIN/COMMIT).
  void exec(const std::string& sql);
  int64_t last_insert_id() const;
  int changes() const;
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Statement {
 public:
  Statement(Connection& c, std::string_view sql);
  Statement(Statement&& other) noexcept : c_(other.c_), st_(other.st_) { other.st_ = nullptr; }
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int i, int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, bool v) { return bind(i, static_cast<int64_t>(v ? 1 : 0)); }
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Statement& bind_blob(int i, std::string_view bytes);
  Statement& bind_null(int i);
  template <typename T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  // Binds every value in order from parameter 1: st.bind_all(a, b, c).
  template <typename... Ts>
  Statement& bind_all(const Ts&... values) {
    int i = 0;
    (bind(++i, values), ...);
    return *this;
  }

  // True while a row is available.
  bool step();
  // Steps a statement that returns no rows.
  void run();
  void reset();

  int columns() const;
  bool is_null(int col) const;
  int64_t int64(int col) const;
  double real(int col) const;
  std::optional<double> opt_real(int col) const;
  std::optional<int64_t> opt_int64(int col) const;
  std::optional<std::string> opt_text(int col) const;
  std::string text(int col) const;
  // The text without a copy: valid until the next step, reset or column call on `col`.
  std::string_view text_view(int col) const;
  std::string blob(int col) const;
  std::string column_name(int col) const;
  int column_type(int col) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, ...

 private:
  Connection& c_;
  sqlite3_stmt* st_ = nullptr;
};

// BEGIN IMMEDIATE takes the write lock up front, so two writers never deadlock upgrading a
// read lock. Rolls back unless commit() was called.
class Transaction {
 public:
  explicit Transaction(Connection& c);
  ~Transaction();
  void commit();

 private:
  Connection& c_;
  bool done_ = false;
};

// UTC "2026-12-12T10:00:00Z".
std::string now_iso();

}  // namespace mpb::db
