#include "mpbench/core/number_list.hpp"

#include <charconv>
#include <cmath>

namespace mpb {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Drops one leading '+' when a digit or '.' follows (from_chars takes '-' but not '+').
std::string_view without_plus(std::string_view text) {
  if (text.size() >= 2 && text[0] == '+' && (is_digit(text[1]) || text[1] == '.'))
    return text.substr(1);
  return text;
}

}  // namespace

std::optional<double> parse_number(std::string_view text) {
  text = without_plus(text);
  // from_chars in general format takes no hex and no spaces, but does take "inf" and "nan";
  // requiring a digit before any letter refuses them.
  const size_t first = text.find_first_not_of("-.");
  if (text.empty() || first == std::string_view::npos || !is_digit(text[first]))
    return std::nullopt;
  double v = 0;
  const auto [end, ec] =
      std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<int64_t> parse_integer(std::string_view text, int64_t min, int64_t max) {
  text = without_plus(text);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < min || v > max)
    return std::nullopt;
  return v;
}

std::optional<uint64_t> parse_unsigned(std::string_view text, uint64_t max) {
  uint64_t v = 0;
  if (text.empty() || !is_digit(text[0])) return std::nullopt;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || end != text.data() + text.size() || v > max) return std::nullopt;
  return v;
}

std::optional<std::vector<double>> parse_number_list(std::string_view text) {
  std::vector<double> out;
  for (;;) {
    const size_t comma = text.find(',');
    const auto v = parse_number(text.substr(0, comma));
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (comma == std::string_view::npos) return out;
    text.remove_prefix(comma + 1);
  }
}

}  // namespace mpb
