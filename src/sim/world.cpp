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
  for (int j = 0; j + 1 < ny_; ++j)
    for (int i = 0; i + 1 < nx_; ++i) {
      const float h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
      const float a = std::hypot(h10 - h00, h01 - h00), b = std::hypot(h11 - h01, h11 - h10);
      const float m = std::max(a, b);
      const std::size_t t = std::size_t(j / K) * tiles_x_ + i / K;
      tile_grad_[t] = std::max(tile_grad_[t], m);
      tile_max_[t] = std::max(tile_max_[t], std::max(std::max(h00, h10), std::max(h01, h11)));
    }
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

float SceneObject::topAbove(double x, double y) const {
  constexpr float kOutside = -std::numeric_limits<float>::infinity();
  const double dx = x - center.x(), dy = y - center.y();
  switch (shape) {
    case ShapeType::kCylinder:
    case ShapeType::kGrass: return dx * dx + dy * dy < double(size.x()) * size.x() ? zMax() : kOutside;
    case ShapeType::kEllipsoid: {
      const double q = (dx * dx) / (double(size.x()) * size.x()) + (dy * dy) / (double(size.y()) * size.y());
      return q < 1.0 ? float(center.z() + size.z() * std::sqrt(1.0 - q)) : kOutside;
    }
    case ShapeType::kCapsule: {
      const double ax = std::cos(yaw), ay = std::sin(yaw);
      const double along = std::clamp(dx * ax + dy * ay, -double(size.y()), double(size.y()));
      const double ex = dx - along * ax, ey = dy - along * ay, e2 = ex * ex + ey * ey, r2 = double(size.x()) * size.x();
      return e2 < r2 ? float(center.z() + std::sqrt(r2 - e2)) : kOutside;
    }
    case ShapeType::kBox: {
      const double c = std::cos(yaw), s = std::sin(yaw);
      return std::abs(c * dx + s * dy) < size.x() && std::abs(-s * dx + c * dy) < size.y() ? zMax() : kOutside;
    }
  }
  return kOutside;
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

// The trail: a meander along x through the map (its phase drawn from the seed); no centre line
// without a trail width.
Trail makeTrail(const TerrainConfig& tc, const Terrain& terrain, std::uint64_t seed) {
  Trail trail;
  trail.width = tc.trail_width;
  Rng trng(detail::hash3(seed, 11, 0));
  const double phase = trng.uniform(0, 2 * M_PI);
  if (tc.trail_width > 0) {
    for (double x = terrain.x0(); x <= terrain.xMax() + 1e-9; x += 0.5)
      trail.centre.emplace_back(x, tc.trail_meander * std::sin(2 * M_PI * x / tc.trail_wavelength + phase));
  }
  return trail;
}

// Every vertex's height (fractal value noise, smoothed towards its coarsest octave near the trail,
// then tilted) and the trail's label; returns each vertex's low-grass cover noise.
std::vector<float> shapeTerrain(const TerrainConfig& tc, std::uint64_t seed, const Trail& trail, Terrain& terrain) {
  const int nx = terrain.nx(), ny = terrain.ny();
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
  return cover;
}

// Low grass on `fraction` of the non-trail ground: the ground vertices whose cover noise reaches
// that quantile.
void labelLowGrass(double fraction, const std::vector<float>& cover, Terrain& terrain) {
  std::vector<float> sorted = cover;
  const std::size_t k = std::min(sorted.size() - 1, std::size_t((1.0 - fraction) * sorted.size()));
  std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
  const float threshold = sorted[k];
  const int nx = terrain.nx();
  for (int j = 0; j < terrain.ny(); ++j)
    for (int i = 0; i < nx; ++i)
      if (terrain.label(i, j) == semantic::kGround && cover[std::size_t(j) * nx + i] >= threshold)
        terrain.label(i, j) = semantic::kLowGrass;
}

// The corridors of the scripted waypoint routes, which stay free of solid objects so that they can
// be driven (none when route_clearance is 0).
std::vector<Trail> routeCorridors(const SimConfig& config) {
  std::vector<Trail> corridors;
  if (!(config.objects.route_clearance > 0)) return corridors;
  for (const auto& [name, route] : config.routes) {
    if (route.follow_trail || route.waypoints.empty()) continue;
    Trail c;
    c.width = 2 * config.objects.route_clearance;
    for (const auto& [x, y] : route.waypoints) c.centre.emplace_back(x, y);
    if (c.centre.size() == 1) c.centre.push_back(c.centre.front());
    corridors.push_back(std::move(c));
  }
  return corridors;
}

// Each object kind draws from its own random stream, hash3(seed, kStreamBase + kind, 0).
enum ObjectKindStream : int {
  kTreeStream = 0,
  kBushStream = 1,
  kRockStream = 2,
  kStoneStream = 3,
  kFallenTrunkStream = 4,
  kHighGrassStream = 5,
};
constexpr int kStreamBase = 100;

// One candidate object: position, radius, height, length, yaw and a spare uniform in [0, 1) for
// the kind's own variation.
struct ObjectDraw {
  double x, y, r, h, len, yaw, extra;
};

// Draws candidate objects of one kind and keeps those whose discs are free of the objects placed
// before and keep their clearances: every kind keeps off the trail and the start; the impassable
// kinds (`blocks`) keep the full spawn clearance and stay off the routes' corridors. Stones are
// physics bodies too, but passable: they may lie on a route (that is where the drives meet the
// bumps the risk labels are about), only the trail itself stays smooth.
class ObjectPlacer {
 public:
  ObjectPlacer(const SimConfig& config, const Terrain& terrain, const Trail& trail)
      : config_(config), terrain_(terrain), trail_(trail), corridors_(routeCorridors(config)),
        placement_(terrain.x0(), terrain.y0(), terrain.xMax(), terrain.yMax()) {}

  // density × area objects of `kind`, each tried up to 30 times; `make(draw)` adds a kept one.
  template <typename Make>
  void place(const ObjectKindConfig& kind, ObjectKindStream stream, bool blocks, Make&& make) {
    Rng rng(detail::hash3(config_.seed, kStreamBase + stream, 0));
    const double area = config_.terrain.size_x * config_.terrain.size_y / 100.0;
    const int count = int(std::round(kind.density * area));
    for (int n = 0; n < count; ++n) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        const ObjectDraw draw = drawObject(kind, rng);
        const std::vector<Disc> discs = footprint(draw, stream == kFallenTrunkStream);
        if (!placement_.free(discs)) continue;
        if (!std::all_of(discs.begin(), discs.end(), [&](const Disc& d) { return keepsClear(d, blocks); })) continue;
        placement_.add(discs);
        make(draw);
        break;
      }
    }
  }

 private:
  static constexpr double kMargin = 1.0;  // objects keep off the map's edge [m]

  ObjectDraw drawObject(const ObjectKindConfig& kind, Rng& rng) const {
    ObjectDraw d;
    d.x = rng.uniform(terrain_.x0() + kMargin, terrain_.xMax() - kMargin);
    d.y = rng.uniform(terrain_.y0() + kMargin, terrain_.yMax() - kMargin);
    d.r = rng.uniform(kind.radius_min, kind.radius_max);
    d.h = rng.uniform(kind.height_min, kind.height_max);
    d.len = rng.uniform(kind.length_min, kind.length_max);
    d.yaw = rng.uniform(0, M_PI);
    d.extra = rng.uniform();
    return d;
  }

  // The discs an object occupies: one, or a fallen trunk's row of discs along its axis.
  static std::vector<Disc> footprint(const ObjectDraw& d, bool fallen_trunk) {
    std::vector<Disc> discs;
    if (!fallen_trunk) {
      discs.push_back({d.x, d.y, std::min(d.r + 0.05, 2.5)});
      return discs;
    }
    const int k = std::max(1, int(std::ceil(d.len / (2 * d.r))));
    for (int s = 0; s <= k; ++s) {
      const double t = -d.len / 2 + d.len * s / k;
      discs.push_back({d.x + t * std::cos(d.yaw), d.y + t * std::sin(d.yaw), d.r + 0.05});
    }
    return discs;
  }

  bool keepsClear(const Disc& d, bool blocks) const {
    const ObjectsConfig& oc = config_.objects;
    const double start_clearance = blocks ? oc.spawn_clearance : 1.0;
    if (std::hypot(d.x - config_.start_x, d.y - config_.start_y) < d.r + start_clearance) return false;
    if (trail_.centre.size() > 1 &&
        trail_.distance(d.x, d.y) < config_.terrain.trail_width / 2 + d.r + oc.trail_clearance)
      return false;
    if (!blocks) return true;
    for (const auto& c : corridors_)
      if (c.distance(d.x, d.y) < c.width / 2 + d.r) return false;
    return true;
  }

  const SimConfig& config_;
  const Terrain& terrain_;
  const Trail& trail_;
  const std::vector<Trail> corridors_;
  Placement placement_;
};

// A fallen trunk: a capsule along `yaw`, resting on the highest ground under its length.
void addFallenTrunk(const Terrain& terrain, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  SceneObject o;
  o.shape = ShapeType::kCapsule;
  o.label = semantic::kFallenTrunk;
  float hmax = 0;
  minHeightOnDisc(terrain, d.x, d.y, d.len / 2, &hmax);
  o.center = Eigen::Vector3f(float(d.x), float(d.y), float(hmax + 0.8 * d.r));
  o.size = Eigen::Vector3f(float(d.r), float(d.len / 2), float(d.r));
  o.yaw = float(d.yaw);
  objects.push_back(o);
}

// A tree: a trunk cylinder sunk 0.3 m into the lowest ground under it and, when canopies are on, a
// canopy ellipsoid (not solid) around its top.
void addTree(const Terrain& terrain, const ObjectsConfig& oc, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  const float base = minHeightOnDisc(terrain, d.x, d.y, d.r);
  SceneObject trunk;
  trunk.shape = ShapeType::kCylinder;
  trunk.label = semantic::kTrunk;
  const float top = float(base + d.h);
  const float bottom = base - 0.3f;
  trunk.center = Eigen::Vector3f(float(d.x), float(d.y), 0.5f * (top + bottom));
  trunk.size = Eigen::Vector3f(float(d.r), float(d.r), 0.5f * (top - bottom));
  objects.push_back(trunk);
  const double rc = std::max(0.5, oc.canopy_radius_ratio * d.h * (0.8 + 0.4 * d.extra));
  if (oc.canopy_radius_ratio > 0) {
    SceneObject canopy;
    canopy.shape = ShapeType::kEllipsoid;
    canopy.label = semantic::kCanopy;
    canopy.solid = false;
    const double rz = 0.7 * rc;
    const double cz = std::max(base + oc.canopy_base + rz, top - 0.3 * rz);
    canopy.center = Eigen::Vector3f(float(d.x), float(d.y), float(cz));
    canopy.size = Eigen::Vector3f(float(rc), float(rc), float(rz));
    objects.push_back(canopy);
  }
}

// A rock: an ellipsoid, slightly flattened in y, its top `h` above the lowest ground under it.
void addRock(const Terrain& terrain, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  SceneObject o;
  o.shape = ShapeType::kEllipsoid;
  o.label = semantic::kRock;
  const float base = minHeightOnDisc(terrain, d.x, d.y, d.r);
  o.size = Eigen::Vector3f(float(d.r), float(d.r * (0.7 + 0.3 * d.extra)), float(d.h / 2 + 0.15));
  o.center = Eigen::Vector3f(float(d.x), float(d.y), float(base + d.h - o.size.z()));
  objects.push_back(o);
}

// A bush: a round ellipsoid, its top `h` above the lowest ground under it.
void addBush(const Terrain& terrain, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  SceneObject o;
  o.shape = ShapeType::kEllipsoid;
  o.label = semantic::kBush;
  const float base = minHeightOnDisc(terrain, d.x, d.y, d.r);
  o.size = Eigen::Vector3f(float(d.r), float(d.r), float(d.h / 2 + 0.1));
  o.center = Eigen::Vector3f(float(d.x), float(d.y), float(base + d.h - o.size.z()));
  objects.push_back(o);
}

// High grass: a grass volume from below the lowest ground to `h` above the highest under it.
void addHighGrass(const Terrain& terrain, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  SceneObject o;
  o.shape = ShapeType::kGrass;
  o.label = semantic::kHighGrass;
  o.solid = false;
  float hmax = 0;
  const float hmin = minHeightOnDisc(terrain, d.x, d.y, d.r, &hmax);
  const float z0 = hmin - 0.1f, z1 = float(hmax + d.h);
  o.center = Eigen::Vector3f(float(d.x), float(d.y), 0.5f * (z0 + z1));
  o.size = Eigen::Vector3f(float(d.r), float(d.r), 0.5f * (z1 - z0));
  o.grass_height = float(d.h);
  objects.push_back(o);
}

// A stone: a small ellipsoid centred on the ground, half of it buried.
void addStone(const Terrain& terrain, const ObjectDraw& d, std::vector<SceneObject>& objects) {
  SceneObject o;
  o.shape = ShapeType::kEllipsoid;
  o.label = semantic::kStone;
  o.center = Eigen::Vector3f(float(d.x), float(d.y), terrain.height(float(d.x), float(d.y)));
  o.size = Eigen::Vector3f(float(d.r), float(d.r), float(d.h));
  objects.push_back(o);
}

// The objects, largest first so that the small ones fill the gaps.
std::vector<SceneObject> placeObjects(const SimConfig& config, const Terrain& terrain, const Trail& trail) {
  const ObjectsConfig& oc = config.objects;
  ObjectPlacer placer(config, terrain, trail);
  std::vector<SceneObject> objects;
  placer.place(oc.fallen_trunks, kFallenTrunkStream, true, [&](const ObjectDraw& d) { addFallenTrunk(terrain, d, objects); });
  placer.place(oc.trees, kTreeStream, true, [&](const ObjectDraw& d) { addTree(terrain, oc, d, objects); });
  placer.place(oc.rocks, kRockStream, true, [&](const ObjectDraw& d) { addRock(terrain, d, objects); });
  placer.place(oc.bushes, kBushStream, true, [&](const ObjectDraw& d) { addBush(terrain, d, objects); });
  placer.place(oc.high_grass, kHighGrassStream, false, [&](const ObjectDraw& d) { addHighGrass(terrain, d, objects); });
  placer.place(oc.stones, kStoneStream, false, [&](const ObjectDraw& d) { addStone(terrain, d, objects); });
  return objects;
}

}  // namespace

World World::generate(const SimConfig& config) {
  config.validate();
  const TerrainConfig& tc = config.terrain;
  const int nx = int(std::round(tc.size_x / tc.resolution)) + 1;
  const int ny = int(std::round(tc.size_y / tc.resolution)) + 1;
  Terrain terrain(nx, ny, tc.resolution, -tc.size_x / 2, -tc.size_y / 2);
  Trail trail = makeTrail(tc, terrain, config.seed);
  const std::vector<float> cover = shapeTerrain(tc, config.seed, trail, terrain);
  if (tc.low_grass_fraction > 0) labelLowGrass(tc.low_grass_fraction, cover, terrain);
  terrain.finalize();
  std::vector<SceneObject> objects = placeObjects(config, terrain, trail);
  World world(std::move(terrain), std::move(objects), std::move(trail));
  world.setGrassDensity(config.objects.grass_density);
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
        // The footprint is the vertical projection of the part a vehicle can touch: the object's
        // surface above the ground and starting below 2 m (a fallen trunk resting on the ground
        // blocks its full width; the uphill rim of a rock sunk into a slope is under the terrain).
        const bool covers = o.topAbove(x, y) > zg && o.zMin() < zg + 2.0f;
        if (covers && rank(o.label) > rank(best)) best = o.label;
      }
      g.label[std::size_t(r) * g.cols + c] = best;
      g.traversable[std::size_t(r) * g.cols + c] = isImpassable(best) ? 0 : 1;
    }
  }
  return g;
}

}  // namespace trav_costmap::sim
