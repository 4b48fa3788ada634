#include "cloud_readers.hpp"

#include <cmath>
#include <limits>

#include "mpbench/core/number_list.hpp"

namespace mpb::cloud {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool equals_lower(std::string_view token, std::string_view word) {
  if (token.size() != word.size()) return false;
  for (size_t i = 0; i < token.size(); ++i)
    if ((token[i] | 0x20) != word[i]) return false;
  return true;
}

}  // namespace

Error format_error(std::string_view format, const std::string& message) {
  return {"parse", std::string(format) + ": " + message};
}

bool parse_coordinate(std::string_view token, double& out) {
  if (const auto v = parse_number(token)) {
    out = *v;
    return true;
  }
  std::string_view word = token;
  if (!word.empty() && (word[0] == '-' || word[0] == '+')) word.remove_prefix(1);
  if (equals_lower(word, "nan") || equals_lower(word, "inf") || equals_lower(word, "infinity")) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  return false;
}

std::string_view Tokens::next() {
  while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  const size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

bool Tokens::at_end() {
  while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  return pos_ == text_.size();
}

}  // namespace mpb::cloud
