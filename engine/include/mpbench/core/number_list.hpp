#pragma once
// Numbers as people type them on the command line and in query strings: one strict grammar for
// the CLI (--start, --crop, --seed, ...), the API (?crop=, ?limit=, ...) and the text readers.
// Decimal only: an optional sign, digits with an optional fraction, an optional exponent
// ("-1", "+2.5", ".5", "3e-2"). Refused: hex floats ("0x1p3"), surrounding spaces, "inf", "nan",
// values that overflow or underflow a double. Callers word the error for their own channel.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mpb {

// A finite decimal number, or nothing.
std::optional<double> parse_number(std::string_view text);

// A decimal integer in [min, max] (no fraction, no exponent), or nothing.
std::optional<int64_t> parse_integer(std::string_view text, int64_t min, int64_t max);
// A non-negative decimal integer no larger than `max` (no sign), or nothing.
std::optional<uint64_t> parse_unsigned(std::string_view text, uint64_t max);

// "x,y,z": the numbers, or nothing when a part is empty or not a number as above.
std::optional<std::vector<double>> parse_number_list(std::string_view text);

}  // namespace mpb
