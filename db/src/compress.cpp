#include "mpbench/db/compress.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

std::string deflate_bytes(std::string_view raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                Z_DEFAULT_COMPRESSION) != Z_OK)
    throw DbError("zlib compression failed");
  out.resize(size);
  return out;
}

std::string inflate_bytes(std::string_view compressed, size_t raw_size) {
  std::string out(raw_size, '\0');
  uLongf size = static_cast<uLongf>(raw_size);
  if (uncompress(reinterpret_cast<Bytef*>(out.data()), &size,
                 reinterpret_cast<const Bytef*>(compressed.data()),
                 static_cast<uLong>(compressed.size())) != Z_OK ||
      size != raw_size)
    throw DbError("corrupt compressed data");
  return out;
}

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr size_t kMaxArtifactBytes = size_t{64} << 20;
}  // namespace

std::string base64_encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::optional<std::string> base64_decode(std::string_view text) {
  if (text.size() % 4 != 0) return std::nullopt;
  int value[256];
  std::fill(std::begin(value), std::end(value), -1);
  for (int k = 0; k < 64; ++k) value[static_cast<unsigned char>(kAlphabet[k])] = k;
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++pad;
        v <<= 6;
        continue;
      }
      if (pad || value[static_cast<unsigned char>(c)] < 0) return std::nullopt;
      v = (v << 6) | static_cast<uint32_t>(value[static_cast<unsigned char>(c)]);
    }
    for (int k = 0; k < 3 - pad; ++k) out += static_cast<char>((v >> (16 - 8 * k)) & 0xff);
  }
  return out;
}

nlohmann::json pack_artifacts(const nlohmann::json& artifacts) {
  const std::string raw = artifacts.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return {{"raw_size", raw.size()}, {"base64", base64_encode(deflate_bytes(raw))}};
}

Result<nlohmann::json> unpack_artifacts(const nlohmann::json& packed) {
  const auto bad = [](const std::string& why) {
    return invalid_argument("artifacts_deflated: " + why);
  };
  if (!packed.is_object() || !packed.contains("raw_size") || !packed.contains("base64") ||
      !packed["raw_size"].is_number_integer() || packed["raw_size"].get<int64_t>() < 0 ||
      !packed["base64"].is_string())
    return bad("must be {\"raw_size\": N, \"base64\": \"...\"}");
  const auto size = packed["raw_size"].get<uint64_t>();
  if (size > kMaxArtifactBytes) return bad("raw_size " + std::to_string(size) + " is above 64 MiB");
  auto bytes = base64_decode(packed["base64"].get<std::string>());
  if (!bytes) return bad("not base64");
  std::string raw;
  try {
    raw = inflate_bytes(*bytes, static_cast<size_t>(size));
  } catch (const DbError& e) {
    return bad(e.what());
  }
  auto j = nlohmann::json::parse(raw, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return bad("not a JSON object once inflated");
  return j;
}

}  // namespace mpb::db
