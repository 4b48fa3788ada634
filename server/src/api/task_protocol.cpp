#include "task_protocol.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>

#include "mpbench/map/mpmap_io.hpp"

namespace mpb::server {

namespace {

using Clock = std::chrono::steady_clock;

bool write_all(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

FrameStatus read_all(int fd, uint8_t* data, size_t size, Clock::time_point deadline) {
  while (size > 0) {
    if (deadline != Clock::time_point::max()) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) return FrameStatus::timeout;
      pollfd p{fd, POLLIN, 0};
      const int rc = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1 << 30)));
      if (rc < 0 && errno == EINTR) continue;
      if (rc == 0) return FrameStatus::timeout;
      if (rc < 0) return FrameStatus::closed;
    }
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return FrameStatus::closed;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return FrameStatus::ok;
}

std::array<double, 3> array3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

}  // namespace

bool write_frame(int fd, const nlohmann::json& message) {
  const std::vector<uint8_t> body = nlohmann::json::to_msgpack(message);
  if (body.size() > kMaxFrameBytes) return false;
  const uint32_t n = static_cast<uint32_t>(body.size());
  const uint8_t head[4] = {static_cast<uint8_t>(n), static_cast<uint8_t>(n >> 8),
                           static_cast<uint8_t>(n >> 16), static_cast<uint8_t>(n >> 24)};
  return write_all(fd, head, 4) && write_all(fd, body.data(), body.size());
}

FrameStatus read_frame(int fd, Clock::time_point deadline, nlohmann::json& message) {
  uint8_t head[4];
  if (auto s = read_all(fd, head, 4, deadline); s != FrameStatus::ok) return s;
  const uint32_t n = uint32_t(head[0]) | uint32_t(head[1]) << 8 | uint32_t(head[2]) << 16 |
                     uint32_t(head[3]) << 24;
  if (n > kMaxFrameBytes) return FrameStatus::invalid;
  std::vector<uint8_t> body(n);
  if (auto s = read_all(fd, body.data(), n, deadline); s != FrameStatus::ok) return s;
  message = nlohmann::json::from_msgpack(body, true, false);
  return message.is_discarded() ? FrameStatus::invalid : FrameStatus::ok;
}

nlohmann::json map_report(const MapInstance& map) {
  const VoxelMap& g = map.planning;
  const std::string data = encode_mpmap(g);
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : map.problems)
    problems.push_back({p.start.x(), p.start.y(), p.start.z(), p.goal.x(), p.goal.y(), p.goal.z()});
  return {{"uid", map.id},
          {"kind", map.record.kind},
          {"params", map.record.params},
          {"seed", static_cast<int64_t>(map.record.seed)},
          {"origin", {g.origin().x(), g.origin().y(), g.origin().z()}},
          {"size", {g.size().x(), g.size().y(), g.size().z()}},
          {"dims", {g.dims().x(), g.dims().y(), g.dims().z()}},
          {"resolution", g.resolution()},
          {"data", nlohmann::json::binary(std::vector<uint8_t>(data.begin(), data.end()))},
          {"ecs",
           {{"density", map.ecs.density},
            {"clutter", map.ecs.clutter},
            {"structure", map.ecs.structure},
            {"radius", map.ecs.radius},
            {"cells", static_cast<int64_t>(map.ecs.cells)},
            {"occupied", static_cast<int64_t>(map.ecs.occupied)}}},
          {"index", map.index},
          {"problems", std::move(problems)}};
}

StoredMapReport parse_map_report(const nlohmann::json& r) {
  StoredMapReport out;
  db::MapRow& row = out.row;
  row.uid = r.at("uid").get<std::string>();
  row.kind = r.at("kind").get<std::string>();
  row.params = r.at("params");
  row.seed = r.at("seed").get<int64_t>();
  row.origin = array3(r.at("origin"));
  row.size = array3(r.at("size"));
  for (int k = 0; k < 3; ++k) row.dims[k] = r.at("dims").at(k).get<int64_t>();
  row.resolution = r.at("resolution").get<double>();
  row.encoding = "mpmap";
  const auto& bytes = r.at("data").get_binary();
  row.data.assign(bytes.begin(), bytes.end());
  const auto& e = r.at("ecs");
  row.ecs = db::EcsRow{e.at("density").get<double>(),   e.at("clutter").get<double>(),
                       e.at("structure").get<double>(), e.at("radius").get<double>(),
                       e.at("cells").get<int64_t>(),    e.at("occupied").get<int64_t>()};
  const int index = r.at("index").get<int>();
  const auto& problems = r.at("problems");
  for (size_t p = 0; p < problems.size(); ++p) {
    db::ProblemRow pr;
    pr.map_index = index;
    pr.problem_index = static_cast<int>(p);
    for (int k = 0; k < 3; ++k) {
      pr.start[k] = problems[p].at(k).get<double>();
      pr.goal[k] = problems[p].at(3 + k).get<double>();
    }
    out.problems.push_back(pr);
  }
  return out;
}

}  // namespace mpb::server
