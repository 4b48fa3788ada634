#pragma once
// Static files of the dashboard (web/, node_modules included), without path traversal.
#include <filesystem>
#include <optional>
#include <string>

namespace mpb::server {

// The MIME type for a file name (.js and .mjs are text/javascript, as ES modules require).
std::string mime_type(const std::string& filename);

// The file under `root` a URL path names, or nullopt when the path is unsafe (a ".." segment,
// a backslash, a NUL) or names nothing. Directories resolve to their index.html.
std::optional<std::filesystem::path> resolve_static_path(const std::filesystem::path& root,
                                                         const std::string& url_path);

}  // namespace mpb::server
