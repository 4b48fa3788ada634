#pragma once
// zlib deflate/inflate of byte strings (trajectories compress ~5-10x as JSON text).
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"

namespace mpb::db {

std::string deflate_bytes(std::string_view raw);
// `raw_size` is the exact uncompressed size, stored beside the blob. Throws DbError on corrupt
// input.
std::string inflate_bytes(std::string_view compressed, size_t raw_size);

// RFC 4648 base64 (with padding), for binary inside JSON text. decode: nullopt on bad input.
std::string base64_encode(std::string_view bytes);
std::optional<std::string> base64_decode(std::string_view text);

// Artifacts inside a result line (`mpbench run --artifacts`): {"raw_size": N, "base64": "..."},
// the JSON text deflated. unpack: an error message for a malformed or oversized value (raw_size
// above 64 MiB is refused before anything is allocated).
nlohmann::json pack_artifacts(const nlohmann::json& artifacts);
Result<nlohmann::json> unpack_artifacts(const nlohmann::json& packed);

}  // namespace mpb::db
