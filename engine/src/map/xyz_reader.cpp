// XYZ text: one point per line, "x y z" separated by spaces, tabs or commas; further columns are
// ignored, '#' starts a comment. The only size is the file's: points are counted as they are
// read, against max_cloud_points.
#include <string>

#include "cloud_readers.hpp"

namespace mpb::cloud {

Result<Points> read_xyz(std::string_view bytes, const AdmissionLimits& limits) {
  Points points;
  size_t line_no = 0, pos = 0, kept_or_dropped = 0;
  std::string line;
  while (pos < bytes.size()) {
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    line.assign(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',') c = ' ';
    Tokens tokens(line);
    if (tokens.at_end()) continue;
    if (++kept_or_dropped > limits.max_cloud_points)
      return admit_count("xyz: points", "max_cloud_points", kept_or_dropped,
                         limits.max_cloud_points)
          .error();
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a)
      if (!parse_coordinate(tokens.next(), p[a]))
        return format_error("xyz",
                            "line " + std::to_string(line_no) + ": expected three numbers 'x y z'");
    if (p.allFinite()) points.push_back(p);
  }
  return points;
}

}  // namespace mpb::cloud
