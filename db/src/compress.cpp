#include "mpbench/db/compress.hpp"

#include <zlib.h>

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

}  // namespace mpb::db
