// Terrain, objects, the object grid, procedural generation and the ground-truth raster.
#include "trav_costmap/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "random.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

using detail::Rng;

// ---------------------------------------------------------------- Terrain
Terrain::Terrain(int nx, int ny, double resolution, double x0, double y0)
    : nx_(nx), ny_(ny), res_(resolution), x0_(x0), y0_(y0), inv_res_(float(1.0 / resolution)) {
  if (nx < 2 || ny < 2) throw std::invalid_argument("Terrain: needs at least 2 x 2 vertices");
  if (!(resolution > 0)) throw std::invalid_argument("Terrain: resolution must be > 0");
  h_.assign(std::size_t(nx) * ny, 0.0f);
  max_gx_ = float(nx - 1) - 1e-4f;
  max_gy_ = float(ny - 1) - 1e-4f;
  label_.assign(std::size_t(nx) * ny, semantic::kGround);
}

Eigen::Vector3f Terrain::normal(float x, float y) const {
  float gx = (x - float(x0_)) * inv_res_, gy = (y - float(y0_)) * inv_res_;
  gx = std::clamp(gx, 0.0f, float(nx_ - 1) - 1e-4f);
  gy = std::clamp(gy, 0.0f, float(ny_ - 1) - 1e-4f);
  const int i = int(gx), j = int(gy);
  const float u = gx - i, v = gy - j;
  const float h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
  float dx, dy;
  if (u + v <= 1.0f) {
    dx = (h10 - h00) * inv_res_;
    dy = (h01 - h00) * inv_res_;
  } else {
    dx = (h11 - h01) * inv_res_;
    dy = (h11 - h10) * inv_res_;
  }
  return Eigen::Vector3f(-dx, -dy, 1.0f).normalized();
}

std::uint8_t Terrain::labelAt(double x, double y) const {
  const int i = std::clamp(int((x - x0_) / res_), 0, nx_ - 1);
  const int j = std::clamp(int((y - y0_) / res_), 0, ny_ - 1);
  return label(i, j);
}

void Terrain::finalize() {
  min_h_ = *std::min_element(h_.begin(), h_.end());
  max_h_ = *std::max_element(h_.begin(), h_.end());
  const int K = kTileVertices;
  tiles_x_ = (nx_ - 2) / K + 1;
  tiles_y_ = (ny_ - 2) / K + 1;
  inv_tile_ = float(1.0 / (K * res_));
  tile_grad_.assign(std::size_t(tiles_x_) * tiles_y_, 0.0f);
  tile_max_.assign(tile_grad_.size(), -std::numeric_limits<float>::infinity());
  float g = 0;
  for (int j = 0; j + 1 < ny_; ++j)
    for (int i = 0; i + 1 < nx_; ++i) {
      const float h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
      const float a = std::hypot(h10 - h00, h01 - h00), b = std::hypot(h11 - h01, h11 - h10);
      const float m = std::max(a, b);
      g = std::max(g, m);
      const std::size_t t = std::size_t(j / K) * tiles_x_ + i / K;
      tile_grad_[t] = std::max(tile_grad_[t], m);
      tile_max_[t] = std::max(tile_max_[t], std::max(std::max(h00, h10), std::max(h01, h11)));
    }
  max_grad_ = g * inv_res_ * 1.01f + 1e-4f;
  for (auto& t : tile_grad_) t = t * inv_res_ * 1.01f + 1e-4f;
  for (auto& t : tile_max_) t += 1e-4f;
  super_x_ = (tiles_x_ - 1) / kSuperTiles + 1;
  super_y_ = (tiles_y_ - 1) / kSuperTiles + 1;
  super_max_.assign(std::size_t(super_x_) * super_y_, -std::numeric_limits<float>::infinity());
  for (int tj = 0; tj < tiles_y_; ++tj)
    for (int ti = 0; ti < tiles_x_; ++ti) {
      float& m = super_max_[std::size_t(tj / kSuperTiles) * super_x_ + ti / kSuperTiles];
      m = std::max(m, tile_max_[std::size_t(tj) * tiles_x_ + ti]);
    }
}

double Terrain::maxSlopeDeg() const { return std::atan(max_grad_) * 180.0 / M_PI; }

// ---------------------------------------------------------------- objects
float SceneObject::horizontalRadius() const {
  switch (shape) {
    case ShapeType::kCylinder:
    case ShapeType::kGrass: return size.x();
    case ShapeType::kEllipsoid: return std::max(size.x(), size.y());
    case ShapeType::kCapsule: return size.x() + size.y();
    case ShapeType::kBox: return std::hypot(size.x(), size.y());
  }
  return 0;
}
float SceneObject::zMin() const {
  switch (shape) {
    case ShapeType::kCapsule: return center.z() - size.x();
    default: return center.z() - size.z();
  }
}
float SceneObject::zMax() const {
  switch (shape) {
    case ShapeType::kCapsule: return center.z() + size.x();
    default: return center.z() + size.z();
  }
}

double Trail::distance(double x, double y) const {
  if (centre.size() < 2) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < centre.size(); ++k) {
    const Eigen::Vector2d a = centre[k], b = centre[k + 1], p(x, y);
    const Eigen::Vector2d ab = b - a;
    if (std::min(a.x(), b.x()) - best > x || std::max(a.x(), b.x()) + best < x) continue;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

// ---------------------------------------------------------------- World
World::World(Terrain terrain, std::vector<SceneObject> objects, Trail trail)
    : terrain_(std::move(terrain)), objects_(std::move(objects)), trail_(std::move(trail)) {
  terrain_.finalize();
  buildGrid();
}

void World::buildGrid() {
  gcols_ = std::max(1, int(std::ceil((terrain_.xMax() - terrain_.x0()) / cell_)));
  grows_ = std::max(1, int(std::ceil((terrain_.yMax() - terrain_.y0()) / cell_)));
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(gcols_) * grows_);
  for (std::uint32_t k = 0; k < objects_.size(); ++k) {
    const auto& o = objects_[k];
    const double r = o.horizontalRadius();
    const int cx0 = std::clamp(int(std::floor((o.center.x() - r - gridX0()) / cell_)), 0, gcols_ - 1);
    const int cx1 = std::clamp(int(std::floor((o.center.x() + r - gridX0()) / cell_)), 0, gcols_ - 1);
    const int cy0 = std::clamp(int(std::floor((o.center.y() - r - gridY0()) / cell_)), 0, grows_ - 1);
    const int cy1 = std::clamp(int(std::floor((o.center.y() + r - gridY0()) / cell_)), 0, grows_ - 1);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) cells[std::size_t(cy) * gcols_ + cx].push_back(k);
  }
  // Each cell's objects sorted by their lowest point: a ray below the canopy stops scanning a cell
  // at the first object that starts above it.
  for (auto& c : cells)
    std::stable_sort(c.begin(), c.end(), [&](std::uint32_t a, std::uint32_t b) { return objects_[a].zMin() < objects_[b].zMin(); });
  cell_start_.assign(cells.size() + 1, 0);
  cell_items_.clear();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    cell_start_[c] = std::uint32_t(cell_items_.size());
    cell_items_.insert(cell_items_.end(), cells[c].begin(), cells[c].end());
  }
  cell_start_[cells.size()] = std::uint32_t(cell_items_.size());
  bounds_.clear();
  for (const auto& o : objects_)
    bounds_.push_back({o.center.x(), o.center.y(), o.horizontalRadius(), o.zMin(), o.zMax()});
  cell_items_.push_back(0);  // keeps cellEnd() of the last cell a valid address
}

std::vector<std::uint32_t> World::objectsNear(double x, double y, double r) const {
  std::vector<std::uint32_t> out;
  const int cx0 = std::clamp(int(std::floor((x - r - gridX0()) / cell_)), 0, gcols_ - 1);
  const int cx1 = std::clamp(int(std::floor((x + r - gridX0()) / cell_)), 0, gcols_ - 1);
  const int cy0 = std::clamp(int(std::floor((y - r - gridY0()) / cell_)), 0, grows_ - 1);
  const int cy1 = std::clamp(int(std::floor((y + r - gridY0()) / cell_)), 0, grows_ - 1);
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx)
      for (const std::uint32_t* p = cellBegin(cx, cy); p != cellEnd(cx, cy); ++p) {
        const auto& o = objects_[*p];
        if (std::hypot(o.center.x() - x, o.center.y() - y) <= o.horizontalRadius() + r) out.push_back(*p);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool World::inHighGrass(double x, double y) const {
  for (std::uint32_t k : objectsNear(x, y, 0.0)) {
    const auto& o = objects_[k];
    if (o.shape == ShapeType::kGrass && std::hypot(o.center.x() - x, o.center.y() - y) < o.size.x()) return true;
  }
  return false;
}

// ---------------------------------------------------------------- generation
namespace {

struct Disc {
  double x, y, r;
};

class Placement {
 public:
  Placement(double x0, double y0, double x1, double y1) : x0_(x0), y0_(y0) {
    cols_ = std::max(1, int((x1 - x0) / kCell) + 1);
    rows_ = std::max(1, int((y1 - y0) / kCell) + 1);
    cells_.resize(std::size_t(cols_) * rows_);
  }
  bool free(const std::vector<Disc>& discs) const {
    for (const auto& d : discs) {
      const int cx0 = cx(d.x - d.r - kMaxR), cx1 = cx(d.x + d.r + kMaxR);
      const int cy0 = cy(d.y - d.r - kMaxR), cy1 = cy(d.y + d.r + kMaxR);
      for (int j = cy0; j <= cy1; ++j)
        for (int i = cx0; i <= cx1; ++i)
          for (const auto& e : cells_[std::size_t(j) * cols_ + i])
            if (std::hypot(e.x - d.x, e.y - d.y) < e.r + d.r) return false;
    }
    return true;
  }
  void add(const std::vector<Disc>& discs) {
    for (const auto& d : discs) cells_[std::size_t(cy(d.y)) * cols_ + cx(d.x)].push_back(d);
  }

 private:
  static constexpr double kCell = 2.0, kMaxR = 2.5;  // placement discs are at most kMaxR
  int cx(double x) const { return std::clamp(int((x - x0_) / kCell), 0, cols_ - 1); }
  int cy(double y) const { return std::clamp(int((y - y0_) / kCell), 0, rows_ - 1); }
  double x0_, y0_;
  int cols_, rows_;
  std::vector<std::vector<Disc>> cells_;
};

float minHeightOnDisc(const Terrain& t, double x, double y, double r, float* max_out = nullptr) {
  float lo = t.height(float(x), float(y)), hi = lo;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4;
    const float h = t.height(float(x + r * std::cos(a)), float(y + r * std::sin(a)));
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  if (max_out) *max_out = hi;
  return lo;
}

}  // namespace

World World::generate(const SimConfig& config) {
  config.validate();
  const TerrainConfig& tc = config.terrain;
  const int nx = int(std::round(tc.size_x / tc.resolution)) + 1;
  const int ny = int(std::round(tc.size_y / tc.resolution)) + 1;
  Terrain terrain(nx, ny, tc.resolution, -tc.size_x / 2, -tc.size_y / 2);
  const std::uint64_t seed = config.seed;

  // Trail: a meander along x through the map, offset so the start lies near it.
  Trail trail;
  trail.width = tc.trail_width;
  Rng trng(detail::hash3(seed, 11, 0));
  const double phase = trng.uniform(0, 2 * M_PI);
  if (tc.trail_width > 0) {
    for (double x = terrain.x0(); x <= terrain.xMax() + 1e-9; x += 0.5)
      trail.centre.emplace_back(x, tc.trail_meander * std::sin(2 * M_PI * x / tc.trail_wavelength + phase));
  }

  const double tilt = std::tan(tc.tilt_deg * M_PI / 180.0);
  std::vector<float> cover(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = terrain.x0() + i * tc.resolution, y = terrain.y0() + j * tc.resolution;
      double h = 0, amp = tc.amplitude, wl = tc.wavelength, coarse = 0;
      for (int o = 0; o < tc.octaves; ++o) {
        const double n = amp * detail::valueNoise(x / wl, y / wl, detail::hash3(seed, 1, o));
        h += n;
        if (o == 0) coarse = n;
        amp *= tc.persistence;
        wl *= 0.5;
      }
      if (tc.trail_width > 0) {
        const double d = trail.distance(x, y);
        const double w = std::clamp(1.0 - (d - tc.trail_width / 2) / 1.0, 0.0, 1.0);
        h += (coarse - h) * tc.trail_smoothing * w;
        if (d < tc.trail_width / 2) terrain.label(i, j) = semantic::kTrail;
      }
      terrain.at(i, j) = float(h + tilt * x);
      cover[std::size_t(j) * nx + i] = float(detail::valueNoise(x / 3.0, y / 3.0, detail::hash3(seed, 2, 0)));
    }
  }
  // Low grass on the requested share of the non-trail ground: threshold at that quantile.
  if (tc.low_grass_fraction > 0) {
    std::vector<float> sorted = cover;
    const std::size_t k = std::min(sorted.size() - 1, std::size_t((1.0 - tc.low_grass_fraction) * sorted.size()));
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    const float thr = sorted[k];
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (terrain.label(i, j) == semantic::kGround && cover[std::size_t(j) * nx + i] >= thr)
          terrain.label(i, j) = semantic::kLowGrass;
  }
  terrain.finalize();

  // Objects, largest first so the small ones fill the gaps.
  const ObjectsConfig& oc = config.objects;
  // Corridors of the scripted waypoint routes stay free of solid objects, so they can be driven.
  std::vector<Trail> corridors;
  if (oc.route_clearance > 0) {
    for (const auto& [name, route] : config.routes) {
      if (route.follow_trail || route.waypoints.empty()) continue;
      Trail c;
      c.width = 2 * oc.route_clearance;
      for (const auto& [x, y] : route.waypoints) c.centre.emplace_back(x, y);
      if (c.centre.size() == 1) c.centre.push_back(c.centre.front());
      corridors.push_back(std::move(c));
    }
  }

  std::vector<SceneObject> objects;
  Placement placement(terrain.x0(), terrain.y0(), terrain.xMax(), terrain.yMax());
  const double area = tc.size_x * tc.size_y / 100.0;
  const double margin = 1.0;  // keep objects off the map's edge
  // `blocks` marks the impassable kinds: they keep clear of the start, the trail and the routes'
  // corridors. Stones are physics bodies too, but passable: they may lie on a route (that is where
  // the drives meet the bumps the risk labels are about), only the trail itself stays smooth.
  auto place = [&](const ObjectKindConfig& kind, int kind_id, bool blocks, auto&& make) {
    Rng rng(detail::hash3(seed, 100 + kind_id, 0));
    const int count = int(std::round(kind.density * area));
    for (int n = 0; n < count; ++n) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        const double x = rng.uniform(terrain.x0() + margin, terrain.xMax() - margin);
        const double y = rng.uniform(terrain.y0() + margin, terrain.yMax() - margin);
        const double r = rng.uniform(kind.radius_min, kind.radius_max);
        const double h = rng.uniform(kind.height_min, kind.height_max);
        const double len = rng.uniform(kind.length_min, kind.length_max);
        const double yaw = rng.uniform(0, M_PI);
        const double extra = rng.uniform();
        std::vector<Disc> discs;
        if (kind_id == 4) {  // fallen trunk: discs along its axis
          const int k = std::max(1, int(std::ceil(len / (2 * r))));
          for (int s = 0; s <= k; ++s) {
            const double t = -len / 2 + len * s / k;
            discs.push_back({x + t * std::cos(yaw), y + t * std::sin(yaw), r + 0.05});
          }
        } else {
          discs.push_back({x, y, std::min(r + 0.05, 2.5)});
        }
        bool ok = placement.free(discs);
        for (const auto& d : discs) {
          if (!ok) break;
          if (std::hypot(d.x - config.start_x, d.y - config.start_y) < d.r + (blocks ? oc.spawn_clearance : 1.0)) ok = false;
          if (trail.centre.size() > 1 && trail.distance(d.x, d.y) < tc.trail_width / 2 + d.r + oc.trail_clearance) ok = false;
          if (blocks)
            for (const auto& c : corridors)
              if (ok && c.distance(d.x, d.y) < c.width / 2 + d.r) ok = false;
        }
        if (!ok) continue;
        placement.add(discs);
        make(x, y, r, h, len, yaw, extra);
        break;
      }
    }
  };

  place(oc.fallen_trunks, 4, true, [&](double x, double y, double r, double, double len, double yaw, double) {
    SceneObject o;
    o.shape = ShapeType::kCapsule;
    o.label = semantic::kFallenTrunk;
    float hmax = 0;
    minHeightOnDisc(terrain, x, y, len / 2, &hmax);
    o.center = Eigen::Vector3f(float(x), float(y), float(hmax + 0.8 * r));
    o.size = Eigen::Vector3f(float(r), float(len / 2), float(r));
    o.yaw = float(yaw);
    objects.push_back(o);
  });
  place(oc.trees, 0, true, [&](double x, double y, double r, double h, double, double, double extra) {
    const float base = minHeightOnDisc(terrain, x, y, r);
    SceneObject trunk;
    trunk.shape = ShapeType::kCylinder;
    trunk.label = semantic::kTrunk;
    const float top = float(base + h);
    const float bottom = base - 0.3f;
    trunk.center = Eigen::Vector3f(float(x), float(y), 0.5f * (top + bottom));
    trunk.size = Eigen::Vector3f(float(r), float(r), 0.5f * (top - bottom));
    objects.push_back(trunk);
    const double rc = std::max(0.5, oc.canopy_radius_ratio * h * (0.8 + 0.4 * extra));
    if (oc.canopy_radius_ratio > 0) {
      SceneObject canopy;
      canopy.shape = ShapeType::kEllipsoid;
      canopy.label = semantic::kCanopy;
      canopy.solid = false;
      const double rz = 0.7 * rc;
      const double cz = std::max(base + oc.canopy_base + rz, top - 0.3 * rz);
      canopy.center = Eigen::Vector3f(float(x), float(y), float(cz));
      canopy.size = Eigen::Vector3f(float(rc), float(rc), float(rz));
      objects.push_back(canopy);
    }
  });
  place(oc.rocks, 2, true, [&](double x, double y, double r, double h, double, double, double extra) {
    SceneObject o;
    o.shape = ShapeType::kEllipsoid;
    o.label = semantic::kRock;
    const float base = minHeightOnDisc(terrain, x, y, r);
    o.size = Eigen::Vector3f(float(r), float(r * (0.7 + 0.3 * extra)), float(h / 2 + 0.15));
    o.center = Eigen::Vector3f(float(x), float(y), float(base + h - o.size.z()));
    objects.push_back(o);
  });
  place(oc.bushes, 1, true, [&](double x, double y, double r, double h, double, double, double) {
    SceneObject o;
    o.shape = ShapeType::kEllipsoid;
    o.label = semantic::kBush;
    const float base = minHeightOnDisc(terrain, x, y, r);
    o.size = Eigen::Vector3f(float(r), float(r), float(h / 2 + 0.1));
    o.center = Eigen::Vector3f(float(x), float(y), float(base + h - o.size.z()));
    objects.push_back(o);
  });
  place(oc.high_grass, 5, false, [&](double x, double y, double r, double h, double, double, double) {
    SceneObject o;
    o.shape = ShapeType::kGrass;
    o.label = semantic::kHighGrass;
    o.solid = false;
    float hmax = 0;
    const float hmin = minHeightOnDisc(terrain, x, y, r, &hmax);
    const float z0 = hmin - 0.1f, z1 = float(hmax + h);
    o.center = Eigen::Vector3f(float(x), float(y), 0.5f * (z0 + z1));
    o.size = Eigen::Vector3f(float(r), float(r), 0.5f * (z1 - z0));
    o.grass_height = float(h);
    objects.push_back(o);
  });
  place(oc.stones, 3, false, [&](double x, double y, double r, double h, double, double, double) {
    SceneObject o;
    o.shape = ShapeType::kEllipsoid;
    o.label = semantic::kStone;
    o.center = Eigen::Vector3f(float(x), float(y), terrain.height(float(x), float(y)));
    o.size = Eigen::Vector3f(float(r), float(r), float(h));
    objects.push_back(o);
  });
  World world(std::move(terrain), std::move(objects), std::move(trail));
  world.setGrassDensity(oc.grass_density);
  return world;
}

World makeFlatWorld(double size, double tilt_deg, std::vector<SceneObject> objects, double resolution) {
  if (!(size > 1)) throw std::invalid_argument("makeFlatWorld: size must be > 1 m");
  const int n = int(std::round(size / resolution)) + 1;
  Terrain t(n, n, resolution, -size / 2, -size / 2);
  const double k = std::tan(tilt_deg * M_PI / 180.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) t.at(i, j) = float(k * (t.x0() + i * resolution));
  return World(std::move(t), std::move(objects));
}

// ---------------------------------------------------------------- ground truth
GroundTruthGrid groundTruthGrid(const World& world, double resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("groundTruthGrid: resolution must be > 0");
  const Terrain& t = world.terrain();
  GroundTruthGrid g;
  g.resolution = resolution;
  g.x0 = t.x0();
  g.y0 = t.y0();
  g.cols = int(std::floor((t.xMax() - t.x0()) / resolution + 1e-9));
  g.rows = int(std::floor((t.yMax() - t.y0()) / resolution + 1e-9));
  g.label.assign(std::size_t(g.cols) * g.rows, semantic::kGround);
  g.traversable.assign(g.label.size(), 1);
  auto rank = [](std::uint8_t l) { return isImpassable(l) ? 3 : l == semantic::kStone ? 2 : l == semantic::kHighGrass ? 1 : 0; };
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double x = g.x0 + (c + 0.5) * resolution, y = g.y0 + (r + 0.5) * resolution;
      const float zg = t.height(float(x), float(y));
      std::uint8_t best = t.labelAt(x, y);
      for (std::uint32_t k : world.objectsNear(x, y, 0.0)) {
        const SceneObject& o = world.objects()[k];
        if (o.label == semantic::kCanopy) continue;
        const double dx = x - o.center.x(), dy = y - o.center.y();
        // The footprint is the vertical projection of the part a vehicle can touch (from the
        // ground up to 2 m): a fallen trunk resting on the ground blocks its full width.
        if (o.zMax() <= zg || o.zMin() >= zg + 2.0f) continue;
        bool covers = false;
        switch (o.shape) {
          case ShapeType::kCylinder:
          case ShapeType::kGrass: covers = dx * dx + dy * dy < o.size.x() * o.size.x(); break;
          case ShapeType::kEllipsoid:
            covers = (dx * dx) / (o.size.x() * o.size.x()) + (dy * dy) / (o.size.y() * o.size.y()) < 1.0;
            break;
          case ShapeType::kCapsule: {
            const double ax = std::cos(o.yaw), ay = std::sin(o.yaw);
            const double along = std::clamp(dx * ax + dy * ay, -double(o.size.y()), double(o.size.y()));
            const double ex = dx - along * ax, ey = dy - along * ay;
            covers = ex * ex + ey * ey < o.size.x() * o.size.x();
            break;
          }
          case ShapeType::kBox: {
            const double c = std::cos(o.yaw), s = std::sin(o.yaw);
            covers = std::abs(c * dx + s * dy) < o.size.x() && std::abs(-s * dx + c * dy) < o.size.y();
            break;
          }
        }
        if (covers && rank(o.label) > rank(best)) best = o.label;
      }
      g.label[std::size_t(r) * g.cols + c] = best;
      g.traversable[std::size_t(r) * g.cols + c] = isImpassable(best) ? 0 : 1;
    }
  }
  return g;
}

}  // namespace trav_costmap::sim
