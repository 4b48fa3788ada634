#pragma once
// A value or an error, in the shape of std::expected (C++23), which GCC 12 does not ship.
// Parsers and loaders return Result<T>; expected planning failures are statuses instead.
#include <string>
#include <utility>
#include <variant>

namespace mpb {

struct Error {
  std::string code;     // machine-readable: "invalid_argument", "io", "parse", "not_found", ...
  std::string message;  // for people: names the offending key, file or value
};

template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit on purpose
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// For operations that return nothing on success.
struct Ok {};
using Status = Result<Ok>;

inline Error invalid_argument(std::string message) {
  return {"invalid_argument", std::move(message)};
}

}  // namespace mpb
