// An external mpbench back-end in C++: the corridor's path flown corner to corner, each straight
// segment a rest-to-rest minimum-jerk quintic whose duration is the shortest that keeps its peak
// speed within v and its peak acceleration within a. It speaks the mpbench planner protocol 1 as
// a back-end (docs/planners.md): one JSON object per line on stdin, one answer per line on stdout.
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

using nlohmann::json;
using Point = std::array<double, 3>;

// The rest-to-rest minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (tau = t / T)
// covers a unit distance with zero speed and acceleration at both ends. Its peaks, per unit
// distance: speed 15/8 / T at tau = 1/2, acceleration 10 / sqrt(3) / T^2 at tau = (3 - sqrt 3)/6.
constexpr double kPeakSpeed = 15.0 / 8.0;
const double kPeakAccel = 10.0 / std::sqrt(3.0);

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

Point point(const json& p) {
  return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2)};
}

double distance(const Point& a, const Point& b) {
  return std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
}

// The path without the points where it goes straight on: the profile stops at every point kept.
std::vector<Point> corners(const std::vector<Point>& path) {
  std::vector<Point> kept{path.front()};
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const Point& a = kept.back();
    const Point &b = path[i], &c = path[i + 1];
    const Point d1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Point d2{c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    const Point cross{d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                      d1[0] * d2[1] - d1[1] * d2[0]};
    const double dot = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2];
    if (std::hypot(cross[0], cross[1], cross[2]) > 1e-9 * (1 + std::abs(dot)) || dot <= 0)
      kept.push_back(b);
  }
  kept.push_back(path.back());
  return kept;
}

// One piece in mpbench's form: x_k(t) = p0_k + u_k L (10 t^3/T^3 - 15 t^4/T^4 + 6 t^5/T^5).
json segment(const Point& p0, const Point& p1, double v, double a) {
  const double length = distance(p0, p1);
  const double duration = std::max(kPeakSpeed * length / v, std::sqrt(kPeakAccel * length / a));
  json rows = json::array();
  for (int k = 0; k < 3; ++k) {
    const double d = p1[k] - p0[k];
    const double t3 = std::pow(duration, 3);
    rows.push_back({p0[k], 0.0, 0.0, 10 * d / t3, -15 * d / (t3 * duration),
                    6 * d / (t3 * duration * duration)});
  }
  return {{"duration", duration}, {"coefficients", rows}};
}

json optimize(const json& req) {
  const double started = cpu_ms();
  const json& params = req.at("params");
  const json& limits = req.at("limits");
  const double v = params.value("speed_fraction", 1.0) * limits.at("v_max").get<double>();
  const double a = params.value("accel_fraction", 1.0) * limits.at("a_max").get<double>();
  const json& corridor = req.at("corridor");
  const json& given =
      corridor.is_object() && !corridor.at("path").empty() ? corridor.at("path") : req.at("path");
  // The corridor's path ends where the front-end's does; begin exactly at the start.
  std::vector<Point> path{point(req.at("start"))};
  for (size_t i = 1; i < given.size(); ++i) path.push_back(point(given[i]));
  json pieces = json::array();
  double total = 0;
  if (path.size() >= 2) {
    path = corners(path);
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      if (distance(path[i], path[i + 1]) < 1e-9) continue;
      pieces.push_back(segment(path[i], path[i + 1], v, a));
      total += pieces.back()["duration"].get<double>();
    }
  }
  json answer{
      {"type", "result"}, {"id", req.at("id")}, {"iterations", pieces.size()}, {"cost", total}};
  if (pieces.empty()) {
    answer["status"] = "invalid_input";
    answer["reason"] = "the path has no length";
  } else {
    answer["status"] = "solved";
    answer["trajectory"] = {{"pieces", pieces}};
  }
  answer["time_ms"] = cpu_ms() - started;
  return answer;
}

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    const json msg = json::parse(line);
    const std::string type = msg.at("type");
    json answer;
    if (type == "hello")
      answer = {{"type", "hello"}, {"protocol", 1}, {"name", "min_jerk"}};
    else if (type == "map")  // the map is not needed: the corridor's path is free
      answer = {{"type", "map_ok"}, {"map_id", msg.at("map_id")}};
    else if (type == "optimize")
      answer = optimize(msg);
    else
      continue;  // a message of a later protocol version: not for us
    std::cout << answer.dump() << "\n" << std::flush;
  }
}
