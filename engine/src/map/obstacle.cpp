#include "mpbench/map/obstacle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

constexpr std::array<const char*, 5> kKinds = {"cylinder", "ellipsoid", "polytope", "ring", "gate"};
// Occupancy is tracked on this grid while placing (the ECS resolution, paper section V-A), so
// the target fraction is met as the ECS will measure it, overlaps and clipping included.
constexpr double kTrackingResolution = 0.2;
constexpr double kSlabThickness = 0.2;  // m, floor and ceiling

// A uniformly random rotation (Shoemake's method for unit quaternions).
Eigen::Matrix3d random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double t2 = 2 * std::numbers::pi * u2, t3 = 2 * std::numbers::pi * u3;
  return Eigen::Quaterniond(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3))
      .normalized()
      .toRotationMatrix();
}

struct ShapeContext {
  Eigen::Vector3d size;
  double min_size, max_size;
  double height_min, height_max;  // fractions of size_z, cylinders
};

// Centre heights are clamped into the box so a shape never floats above the map (z in [lo, hi]
// when it fits, the middle otherwise).
double fit_height(Rng& rng, double half, double size_z) {
  const double lo = half, hi = size_z - half;
  return hi > lo ? rng.uniform(lo, hi) : size_z / 2;
}

Primitive make_shape(int kind, const Eigen::Vector2d& xy, const ShapeContext& c, Rng& rng) {
  const double s = rng.uniform(c.min_size, c.max_size);  // characteristic size of this shape
  switch (kind) {
    case 0: {  // a vertical cylinder standing on the floor (a tree trunk, a pillar)
      Cylinder cyl;
      cyl.radius = s / 2;
      cyl.half_height = rng.uniform(c.height_min, c.height_max) * c.size.z() / 2;
      cyl.center = Eigen::Vector3d(xy.x(), xy.y(), cyl.half_height);
      return cyl;
    }
    case 1: {  // an ellipsoid of any orientation
      Ellipsoid e;
      e.semi_axes = Eigen::Vector3d(s / 2, rng.uniform(c.min_size, c.max_size) / 2,
                                    rng.uniform(c.min_size, c.max_size) / 2);
      e.rotation = random_rotation(rng);
      e.center = Eigen::Vector3d(xy.x(), xy.y(), rng.uniform(0, c.size.z()));
      return e;
    }
    case 2: {  // a rotated box with three corners cut off by random planes: convex, bounded
      const Eigen::Vector3d h(s / 2, rng.uniform(c.min_size, c.max_size) / 2,
                              rng.uniform(c.min_size, c.max_size) / 2);
      const Eigen::Matrix3d R = random_rotation(rng);
      const Eigen::Vector3d center(xy.x(), xy.y(), rng.uniform(0, c.size.z()));
      ConvexPolytope poly;
      poly.A.resize(9, 3);
      poly.b.resize(9);
      for (int a = 0; a < 3; ++a) {
        poly.A.row(2 * a) = R.col(a).transpose();
        poly.b[2 * a] = R.col(a).dot(center) + h[a];
        poly.A.row(2 * a + 1) = -R.col(a).transpose();
        poly.b[2 * a + 1] = -R.col(a).dot(center) + h[a];
      }
      for (int k = 6; k < 9; ++k) {
        Eigen::Vector3d n(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        if (n.norm() < 1e-6) n = Eigen::Vector3d::UnitX();
        n.normalize();
        // The box reaches support = sum_a |n . R_a| h_a along n; cut between 40 % and 90 % of it.
        const double support = (R.transpose() * n).cwiseAbs().dot(h);
        poly.A.row(k) = n.transpose();
        poly.b[k] = n.dot(center) + rng.uniform(0.4, 0.9) * support;
      }
      const Eigen::Vector3d e = R.cwiseAbs() * h;
      poly.box = Eigen::AlignedBox3d(center - e, center + e);
      return poly;
    }
    case 3: {  // a vertical ring (torus) to fly through, facing a random horizontal direction
      Ring ring;
      ring.major_radius = s / 2;
      ring.minor_radius = std::max(0.1, rng.uniform(0.15, 0.3) * ring.major_radius);
      const double yaw = rng.uniform(0, 2 * std::numbers::pi);
      // Local z (the normal) horizontal: rotate the x axis up to z, then yaw.
      ring.rotation =
          yaw_rotation(yaw) *
          Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const double half = ring.major_radius + ring.minor_radius;
      ring.center = Eigen::Vector3d(xy.x(), xy.y(), fit_height(rng, half, c.size.z()));
      return ring;
    }
    default: {  // a rectangular racing gate, upright, facing a random horizontal direction
      Gate gate;
      gate.half_width = s / 2;
      gate.half_height = rng.uniform(0.7, 1.3) * s / 2;
      gate.bar = std::max(0.15, 0.2 * s);
      gate.half_depth = gate.bar;  // as deep as two bars: a solid frame, not a sheet
      gate.rotation = yaw_rotation(rng.uniform(0, 2 * std::numbers::pi));
      gate.center = Eigen::Vector3d(xy.x(), xy.y(), fit_height(rng, gate.half_height, c.size.z()));
      return gate;
    }
  }
}

}  // namespace

ParamSpecs obstacle_params() {
  ParamSpecs specs = {
      {"size_x", 20.0, 1.0, 200.0, "m, map extent along x", false, {}},
      {"size_y", 10.0, 1.0, 200.0, "m, map extent along y", false, {}},
      {"size_z", 5.0, 0.5, 50.0, "m, map extent along z", false, {}},
      {"fraction",
       0.125,
       0.0,
       0.6,
       "target occupied fraction of the volume; drawn uniformly from [0, 0.25] when not given",
       false,
       {}},
  };
  for (const char* kind : kKinds)
    specs.push_back({std::string("share_") + kind,
                     0.5,
                     0.0,
                     1.0,
                     std::string("relative share of the target volume made of ") + kind +
                         "s (shares are normalised by their sum); drawn from [0, 1] when not given",
                     false,
                     {}});
  specs.push_back({"scale",
                   0.4,
                   0.02,
                   2.0,
                   "largest shape size as a fraction of the map height (size_z)",
                   false,
                   {}});
  specs.push_back(
      {"min_size", 0.2, 0.05, 20.0, "m, smallest shape size (diameter, width)", false, {}});
  specs.push_back({"height_min",
                   0.3,
                   0.01,
                   1.0,
                   "shortest cylinder, as a fraction of the map height",
                   false,
                   {}});
  specs.push_back({"height_max",
                   1.0,
                   0.01,
                   1.0,
                   "tallest cylinder, as a fraction of the map height",
                   false,
                   {}});
  specs.push_back({"floor", 0.0, 0.0, 1.0, "1: add a 0.2 m floor slab", true, {}});
  specs.push_back({"ceiling", 0.0, 0.0, 1.0, "1: add a 0.2 m ceiling slab", true, {}});
  specs.push_back({"max_shapes",
                   2000.0,
                   1.0,
                   100000.0,
                   "placement attempts per kind before giving up on its share",
                   true,
                   {}});
  return specs;
}

Result<Environment> generate_obstacle(ParamValues params, const nlohmann::json& given,
                                      uint64_t seed) {
  auto is_given = [&](const std::string& key) { return given.is_object() && given.contains(key); };
  // Draws of defaulted parameters use their own stream and are made whether or not the value was
  // given, so that passing record.params back reproduces the placement stream exactly.
  Rng draw(derive_seed(seed, 0));
  const double drawn_fraction = draw.uniform(0.0, 0.25);
  if (!is_given("fraction")) params.set("fraction", drawn_fraction);
  for (const char* kind : kKinds) {
    const std::string key = std::string("share_") + kind;
    const double drawn = draw.uniform();
    if (!is_given(key)) params.set(key, drawn);
  }

  const Eigen::Vector3d size(params.get("size_x"), params.get("size_y"), params.get("size_z"));
  ShapeContext ctx;
  ctx.size = size;
  ctx.min_size = params.get("min_size");
  ctx.max_size = std::max(ctx.min_size, params.get("scale") * size.z());
  ctx.height_min = params.get("height_min");
  ctx.height_max = params.get("height_max");
  if (ctx.height_min > ctx.height_max)
    return invalid_argument("obstacle: 'height_min' must not exceed 'height_max'");
  double share_sum = 0;
  for (const char* kind : kKinds) share_sum += params.get(std::string("share_") + kind);
  const double fraction = params.get("fraction");
  if (fraction > 0 && share_sum <= 0)
    return invalid_argument("obstacle: the shares ('share_cylinder', ...) must not all be zero");

  VoxelMap tracking = VoxelMap::covering(Eigen::Vector3d::Zero(), size, kTrackingResolution);
  const double total = static_cast<double>(tracking.cell_count());
  const int max_shapes = params.get_int("max_shapes");
  Rng rng(derive_seed(seed, 1));
  Scene scene;
  for (int kind = 0; kind < static_cast<int>(kKinds.size()); ++kind) {
    const double share = params.get(std::string("share_") + kKinds[kind]) / share_sum;
    const double target = fraction * share * total;  // cells this kind should add
    double added = 0;
    for (int attempt = 0; attempt < max_shapes && added < target; ++attempt) {
      // Uniform in the volume, but only where there is no obstacle yet (free space).
      const Eigen::Vector3d at = rng.uniform_in_box(Eigen::Vector3d::Zero(), size);
      if (tracking.occupied(
              tracking.to_index(at).cwiseMin(tracking.dims() - Eigen::Vector3i::Ones())))
        continue;
      Primitive shape = make_shape(kind, at.head<2>(), ctx, rng);
      added += static_cast<double>(rasterize_into(shape, tracking));
      scene.primitives.push_back(std::move(shape));
    }
  }
  auto add_slab = [&](double z0) {
    WallBox slab;
    slab.center = Eigen::Vector3d(size.x() / 2, size.y() / 2, z0 + kSlabThickness / 2);
    slab.half_extents = Eigen::Vector3d(size.x() / 2, size.y() / 2, kSlabThickness / 2);
    scene.primitives.push_back(slab);
  };
  if (params.get_int("floor")) add_slab(0);
  if (params.get_int("ceiling")) add_slab(size.z() - kSlabThickness);

  Environment env;
  env.origin = Eigen::Vector3d::Zero();
  env.size = size;
  env.source = std::move(scene);
  env.record.kind = "obstacle";
  env.record.params = params.to_json();
  env.record.seed = seed;
  return env;
}

}  // namespace mpb
