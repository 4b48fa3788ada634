#include "mpbench/map/octomap_file.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

namespace mpb {
namespace {

Error octomap_error(const std::string& format, const std::string& message) {
  return {"parse", format + ": " + message};
}

constexpr int kTreeDepth = 16;  // liboctomap's fixed depth: 2^16 finest cells per axis

struct Header {
  std::string id;
  double resolution = 0;
  size_t data = 0;  // offset of the node data
};

// "# Octomap OcTree binary file" / "# Octomap OcTree file", then "id T", "size N", "res R",
// comments, and "data" on a line of its own.
Result<Header> read_header(std::string_view bytes, const std::string& format) {
  const std::string_view magic =
      format == "bt" ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  if (bytes.substr(0, magic.size()) != magic)
    return octomap_error(format, "not an OctoMap ." + format + " file (first line must be '" +
                                     std::string(magic) + "')");
  Header h;
  size_t pos = 0;
  bool have_res = false;
  for (int line_no = 0; line_no < 1000; ++line_no) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) return octomap_error(format, "no 'data' line in the header");
    std::string line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "data") {
      h.data = pos;
      if (h.id.empty()) h.id = "OcTree";  // old .bt files carry no id line
      if (!have_res) return octomap_error(format, "no 'res' line in the header");
      return h;
    }
    if (key == "id") {
      ls >> h.id;
    } else if (key == "res") {
      ls >> h.resolution;
      have_res = true;
      if (!ls || !std::isfinite(h.resolution) || h.resolution <= 0)
        return octomap_error(format, "bad resolution line '" + line + "'");
    } else if (key == "size") {
      long long size = -1;
      ls >> size;
      if (!ls || size < 0) return octomap_error(format, "bad size line '" + line + "'");
    } else {
      return octomap_error(format, "unexpected header line '" + line.substr(0, 40) + "'");
    }
  }
  return octomap_error(format, "the header has no 'data' line in its first 1000 lines");
}

// Walks the node structure as liboctomap will read it, without building anything: every
// node's bytes present, no node below the tree depth. Counts the leaves.
class StructureCheck {
 public:
  StructureCheck(std::string_view data, size_t payload) : data_(data), payload_(payload) {}

  // .bt: a node is 2 bytes, 2 bits per child: 10 free leaf, 01 occupied leaf, 11 inner.
  bool binary_node(int depth) {
    if (data_.size() - pos_ < 2) return fail("the node data is truncated");
    const uint16_t bits = static_cast<uint8_t>(data_[pos_]) |
                          static_cast<uint16_t>(static_cast<uint8_t>(data_[pos_ + 1]) << 8);
    pos_ += 2;
    for (int i = 0; i < 8; ++i) {
      const int code = (bits >> (2 * i)) & 3;
      if (code == 1 || code == 2) ++leaves_;
      if (code != 3) continue;
      if (depth + 1 >= kTreeDepth) return fail("a node lies deeper than the tree depth of 16");
      if (!binary_node(depth + 1)) return false;
    }
    return true;
  }

  // .ot: a node is its payload (value, colour, stamp), then one byte of child flags.
  bool full_node(int depth) {
    if (data_.size() - pos_ < payload_ + 1) return fail("the node data is truncated");
    const uint8_t children = static_cast<uint8_t>(data_[pos_ + payload_]);
    pos_ += payload_ + 1;
    if (children == 0) ++leaves_;
    for (int i = 0; i < 8; ++i) {
      if (!(children & (1u << i))) continue;
      if (depth + 1 > kTreeDepth) return fail("a node lies deeper than the tree depth of 16");
      if (!full_node(depth + 1)) return false;
    }
    return true;
  }

  uint64_t leaves() const { return leaves_; }
  const std::string& problem() const { return problem_; }

 private:
  bool fail(std::string m) {
    problem_ = std::move(m);
    return false;
  }
  std::string_view data_;
  size_t payload_;
  size_t pos_ = 0;
  uint64_t leaves_ = 0;
  std::string problem_;
};

template <typename Tree>
void collect_leaves(const Tree& tree, OctomapScan& out) {
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    // Centres from the key in double precision: the iterator's float coordinates are off by up
    // to 1e-7 m, enough to make a leaf face that lies on a cell face reach into the next cell.
    const unsigned depth = it.getDepth();
    const double size = tree.getNodeSize(depth), half = size / 2;
    const octomap::OcTreeKey& key = it.getKey();
    const Eigen::Vector3d centre(tree.keyToCoord(key[0], depth), tree.keyToCoord(key[1], depth),
                                 tree.keyToCoord(key[2], depth));
    const Eigen::AlignedBox3d box(centre.array() - half, centre.array() + half);
    out.bounds.extend(box);
    const double volume = size * size * size;
    if (tree.isNodeOccupied(*it)) {
      out.boxes.occupied.push_back(box);
      out.occupied_m3 += volume;
    } else {
      out.boxes.known_free.push_back(box);
      out.free_m3 += volume;
    }
  }
  out.nodes = tree.size();
}

}  // namespace

Result<OctomapScan> read_octomap(std::string_view bytes, const std::string& format,
                                 const OctomapReadOptions& options) {
  if (format != "bt" && format != "ot")
    return invalid_argument("unknown OctoMap format '" + format + "' (bt or ot)");
  auto header = read_header(bytes, format);
  if (!header) return header.error();
  if (header->resolution < options.min_resolution)
    return Error{"limit_exceeded",
                 format + ": resolution " + std::to_string(header->resolution) +
                     " m is below min_resolution = " + std::to_string(options.min_resolution)};
  size_t payload = 0;
  if (format == "ot") {
    if (header->id == "OcTree")
      payload = sizeof(float);
    else if (header->id == "ColorOcTree")
      payload = sizeof(float) + sizeof(octomap::ColorOcTreeNode::Color);
    else if (header->id == "OcTreeStamped")
      payload = sizeof(float);  // its stamp is not written: only the log-odds value
    else
      return octomap_error(format, "tree type '" + header->id +
                                       "' is not an occupancy tree mpbench reads (OcTree, "
                                       "ColorOcTree, OcTreeStamped)");
  } else if (header->id != "OcTree") {
    return octomap_error(format, "a .bt file holds an OcTree, not '" + header->id + "'");
  }
  const std::string_view data = bytes.substr(header->data);
  OctomapScan out;
  out.tree_type = header->id;
  out.resolution = header->resolution;
  if (!data.empty()) {
    StructureCheck check(data, payload);
    const bool ok = format == "bt" ? check.binary_node(0) : check.full_node(0);
    if (!ok) return octomap_error(format, check.problem());
    if (check.leaves() > options.max_leaves)
      return Error{"limit_exceeded",
                   format + ": " + std::to_string(check.leaves()) +
                       " leaves exceeds max_cloud_points = " + std::to_string(options.max_leaves)};
  }
  // The node data goes to the trees' own readBinaryData / readData (templates in liboctomap's
  // headers), not to readBinary / AbstractOcTree::read: those parse the header again and print
  // "Reading octree type ..." and "Done (N nodes)" to std::cerr on every call (Debian builds
  // liboctomap with its debug output on), which would land in the CLI's and server's output.
  std::istringstream in{std::string(data)};
  if (format == "bt") {
    octomap::OcTree tree(header->resolution);
    if (!data.empty() && !tree.readBinaryData(in))
      return octomap_error(format, "liboctomap could not read the tree");
    collect_leaves(tree, out);
    return out;
  }
  auto read_full = [&](auto& tree) -> Status {
    if (!data.empty() && !tree.readData(in))
      return octomap_error(format, "liboctomap could not read the tree");
    collect_leaves(tree, out);
    return Ok{};
  };
  Status read = Ok{};
  if (header->id == "ColorOcTree") {
    octomap::ColorOcTree tree(header->resolution);
    read = read_full(tree);
  } else if (header->id == "OcTreeStamped") {
    octomap::OcTreeStamped tree(header->resolution);
    read = read_full(tree);
  } else {
    octomap::OcTree tree(header->resolution);
    read = read_full(tree);
  }
  if (!read) return read.error();
  return out;
}

}  // namespace mpb
