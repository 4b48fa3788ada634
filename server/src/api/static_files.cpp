#include "mpbench/server/static_files.hpp"

#include <algorithm>
#include <map>

namespace mpb::server {

std::string mime_type(const std::string& filename) {
  static const std::map<std::string, std::string> kTypes = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".wasm", "application/wasm"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/plain; charset=utf-8"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
  };
  std::string ext = std::filesystem::path(filename).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  auto it = kTypes.find(ext);
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

std::optional<std::filesystem::path> resolve_static_path(const std::filesystem::path& root,
                                                         const std::string& url_path) {
  namespace fs = std::filesystem;
  if (root.empty() || url_path.empty() || url_path[0] != '/') return std::nullopt;
  // Checked segment by segment on the decoded path: "..", "." tricks, backslashes (Windows-style
  // separators some clients send) and NULs never reach the file system.
  fs::path rel;
  size_t pos = 1;
  while (pos <= url_path.size()) {
    size_t slash = url_path.find('/', pos);
    std::string seg =
        url_path.substr(pos, slash == std::string::npos ? std::string::npos : slash - pos);
    if (seg == ".." || seg.find('\\') != std::string::npos || seg.find('\0') != std::string::npos)
      return std::nullopt;
    if (!seg.empty() && seg != ".") rel /= seg;
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  fs::path p = root / rel;
  std::error_code ec;
  if (fs::is_directory(p, ec)) p /= "index.html";
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  return p;
}

}  // namespace mpb::server
