#pragma once
// zlib deflate/inflate of byte strings (trajectories compress ~5-10x as JSON text).
#include <string>
#include <string_view>

namespace mpb::db {

std::string deflate_bytes(std::string_view raw);
// `raw_size` is the exact uncompressed size, stored beside the blob. Throws DbError on corrupt
// input.
std::string inflate_bytes(std::string_view compressed, size_t raw_size);

}  // namespace mpb::db
