// Fast ray casting against the World (see ray_caster.hpp for the method).
#include "trav_costmap/sim/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "random.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

RayCaster::RayCaster(const World& world) : world_(world) {}

namespace {

// One ray's march over the terrain (RayCaster::castTerrain): the ray, the terrain and the constants
// every step uses.
class TerrainMarch {
 public:
  TerrainMarch(const Terrain& terrain, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max)
      : T_(terrain), o_(o), d_(d), t_max_(t_max),
        x0_(float(terrain.x0())), y0_(float(terrain.y0())),
        xmax_(float(terrain.xMax())), ymax_(float(terrain.yMax())),
        ts_(terrain.tileSize()), inv_ts_(1.0f / ts_), ss_(terrain.superTileSize()), inv_ss_(1.0f / ss_),
        inv_dx_(std::abs(d.x()) > 1e-9f ? 1.0f / d.x() : std::numeric_limits<float>::infinity()),
        inv_dy_(std::abs(d.y()) > 1e-9f ? 1.0f / d.y() : std::numeric_limits<float>::infinity()),
        dxy_(std::sqrt(d.x() * d.x() + d.y() * d.y())),
        cell_len_(dxy_ > 1e-6f ? float(terrain.resolution()) / dxy_ : 1e9f) {}

  // Tile by tile: skip a tile the ray passes above; inside a tile, steps bounded by the tile's
  // gradient never overshoot the surface (a Lipschitz march), so they converge in a few steps.
  bool firstHit(float t_min, float& t_out) const {
    float t = t_min;
    float ft = heightAbove(t);
    bool ft_valid = true;  // ft is heightAbove(t); false after a skip moved t without sampling
    if (ft <= 0) {
      t_out = t;
      return true;
    }
    for (int tiles = 0; tiles < 100000 && t < t_max_; ++tiles) {
      const float px = o_.x() + t * d_.x(), py = o_.y() + t * d_.y(), z = o_.z() + t * d_.z();
      if (px < x0_ || py < y0_ || px > xmax_ || py > ymax_) return false;
      if (d_.z() >= 0 && z > T_.maxHeight()) return false;
      float t_next;
      TileSpan span;
      if (skipAboveSuperTile(t, px, py, z, t_next)) {
        t = t_next;
        ft_valid = false;
        continue;
      }
      if (!tileSpan(t, px, py, z, span)) {
        t = span.t_exit;
        ft_valid = false;
        continue;
      }
      float t_end, f_end;
      if (marchTile(span, t, ft, ft_valid, t_out, t_end, f_end)) return true;
      if (t_end >= t_max_) return false;
      t = t_end;
      ft = f_end;
      ft_valid = true;
    }
    return false;
  }

 private:
  static constexpr float kEps = 2e-3f, kMinStep = 0.01f;

  // The tile the march is in and the ray's part in it that may reach the ground.
  struct TileSpan {
    int ti = 0, tj = 0;
    float t_enter = 0, t_exit = 0;
  };

  // Height of the ray above the ground at t (<= 0: at or below the surface).
  float heightAbove(float t) const {
    return o_.z() + t * d_.z() - T_.height(o_.x() + t * d_.x(), o_.y() + t * d_.y());
  }

  // Exit distance of the ray from the square cell of size `size` holding (px, py).
  float cellExit(float px, float py, float size, float inv_size) const {
    const int ci = int((px - x0_) * inv_size), cj = int((py - y0_) * inv_size);
    const float bx = x0_ + float(d_.x() > 0 ? ci + 1 : ci) * size, by = y0_ + float(d_.y() > 0 ? cj + 1 : cj) * size;
    return std::min((bx - o_.x()) * inv_dx_, (by - o_.y()) * inv_dy_);
  }

  // True when the ray at t, (px, py, z), is above its super tile's highest point and `t_next`
  // (where it leaves the super tile or comes down to that height) is a real step on.
  bool skipAboveSuperTile(float t, float px, float py, float z, float& t_next) const {
    const int si = std::min(int((px - x0_) * inv_ss_), T_.superTilesX() - 1);
    const int sj = std::min(int((py - y0_) * inv_ss_), T_.superTilesY() - 1);
    const float smax = T_.superMaxHeight(si, sj);
    if (!(z > smax)) return false;
    float s_exit = cellExit(px, py, ss_, inv_ss_);
    if (!(s_exit > t)) s_exit = t;
    s_exit = s_exit + 1e-4f;
    const float t_down = d_.z() < 0 ? t + (z - smax) / -d_.z() : std::numeric_limits<float>::infinity();
    t_next = std::min(s_exit, t_down);
    return t_next > t + 1e-3f;
  }

  // The tile under (px, py) and where the ray leaves it; false when the ray stays above the tile's
  // highest point up to there, else the span starts where the ray first comes down to that point.
  bool tileSpan(float t, float px, float py, float z, TileSpan& span) const {
    span.ti = std::min(int((px - x0_) * inv_ts_), T_.tilesX() - 1);
    span.tj = std::min(int((py - y0_) * inv_ts_), T_.tilesY() - 1);
    const float bx = x0_ + (d_.x() > 0 ? span.ti + 1 : span.ti) * ts_, by = y0_ + (d_.y() > 0 ? span.tj + 1 : span.tj) * ts_;
    float t_exit = std::min((bx - o_.x()) * inv_dx_, (by - o_.y()) * inv_dy_);
    if (!(t_exit > t)) t_exit = t;  // on the boundary: the nudge below moves on
    span.t_exit = std::min(t_exit + 1e-4f, t_max_);
    const float hmax = T_.tileMaxHeight(span.ti, span.tj);
    span.t_enter = t;
    if (z > hmax) {
      if (d_.z() >= 0) return false;
      span.t_enter = t + (z - hmax) / -d_.z();
      if (span.t_enter >= span.t_exit) return false;
    }
    return true;
  }

  // The Lipschitz march through one tile, from span.t_enter (ft is heightAbove(t) when ft_valid).
  // True with `t_hit` at a hit; else false with the last sample (t_end, f_end) at the tile's exit.
  bool marchTile(const TileSpan& span, float t, float ft, bool ft_valid, float& t_hit, float& t_end,
                 float& f_end) const {
    const float rate = T_.tileGradient(span.ti, span.tj) * dxy_ - d_.z();
    float tc = span.t_enter, fc = (tc == t && ft_valid) ? ft : heightAbove(tc);
    float tp = -1, fp = 0;  // previous sample in this tile
    bool next_tile = false;
    while (!next_tile) {
      if (fc < kEps) {
        t_hit = tc;
        return true;
      }
      float step = rate > 0 ? std::max(fc / rate, kMinStep) : (span.t_exit - tc);
      // Where the ground approaches steadily, jump to the secant's root, at most one cell ahead:
      // within one cell the surface is two planes, so nothing is skipped but a sliver of a ridge,
      // and an overshoot is caught by the sign change below.
      if (tp >= 0 && fp > fc) {
        const float secant = fc * (tc - tp) / (fp - fc);
        step = std::max(step, std::min(secant, cell_len_));
      }
      tp = tc;
      fp = fc;
      float tn = tc + step;
      if (tn >= span.t_exit) {
        tn = span.t_exit;
        next_tile = true;
      }
      const float fn = heightAbove(tn);
      if (fn <= 0) {
        t_hit = surfaceBetween(tc, fc, tn, fn);
        return true;
      }
      tc = tn;
      fc = fn;
    }
    t_end = tc;
    f_end = fc;
    return false;
  }

  // The surface lies between a (above it, fa > 0) and b (fb <= 0): regula falsi (Illinois) until
  // the bracket is small.
  float surfaceBetween(float a, float fa, float b, float fb) const {
    int side = 0;
    for (int k = 0; k < 20 && b - a > 2e-3f; ++k) {
      const float m = a + (b - a) * fa / (fa - fb);
      const float fm = heightAbove(m);
      if (fm > 0) {
        a = m;
        fa = fm;
        if (side == -1) fb *= 0.5f;
        side = -1;
      } else {
        b = m;
        fb = fm;
        if (side == 1) fa *= 0.5f;
        side = 1;
      }
      if (std::abs(fm) < 5e-4f) break;
    }
    return a + (b - a) * fa / (fa - fb);
  }

  const Terrain& T_;
  const Eigen::Vector3f& o_;
  const Eigen::Vector3f& d_;
  const float t_max_;
  const float x0_, y0_, xmax_, ymax_;
  const float ts_, inv_ts_, ss_, inv_ss_;  // tile and super-tile sizes [m]
  const float inv_dx_, inv_dy_;
  const float dxy_;       // horizontal length of the (unit) direction
  const float cell_len_;  // ray length across one terrain cell horizontally
};

}  // namespace

bool RayCaster::castTerrain(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_max,
                            float& t_out) const {
  return TerrainMarch(world_.terrain(), o, d, t_max).firstHit(t_min, t_out);
}

namespace {

// Entry distance of a ray into a vertical cylinder's side or top cap; false if missed or behind.
bool cylinderEntry(const SceneObject& c, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float& t_in,
                   float& t_out, Eigen::Vector3f& n_in) {
  const float r = c.size.x();
  const float z0 = c.center.z() - c.size.z(), z1 = c.center.z() + c.size.z();
  const float ox = o.x() - c.center.x(), oy = o.y() - c.center.y();
  const float a = d.x() * d.x() + d.y() * d.y();
  float ta, tb;
  if (a < 1e-12f) {
    if (ox * ox + oy * oy > r * r) return false;
    ta = -std::numeric_limits<float>::infinity();
    tb = std::numeric_limits<float>::infinity();
  } else {
    const float b = ox * d.x() + oy * d.y();
    const float cc = ox * ox + oy * oy - r * r;
    const float disc = b * b - a * cc;
    if (disc < 0) return false;
    const float s = std::sqrt(disc);
    ta = (-b - s) / a;
    tb = (-b + s) / a;
  }
  // Slab in z.
  float tz0, tz1;
  if (std::abs(d.z()) < 1e-12f) {
    if (o.z() < z0 || o.z() > z1) return false;
    tz0 = -std::numeric_limits<float>::infinity();
    tz1 = std::numeric_limits<float>::infinity();
  } else {
    tz0 = (z0 - o.z()) / d.z();
    tz1 = (z1 - o.z()) / d.z();
    if (tz0 > tz1) std::swap(tz0, tz1);
  }
  t_in = std::max(ta, tz0);
  t_out = std::min(tb, tz1);
  if (t_in > t_out) return false;
  if (ta >= tz0) {
    n_in = Eigen::Vector3f(ox + ta * d.x(), oy + ta * d.y(), 0) / r;
  } else {
    n_in = Eigen::Vector3f(0, 0, d.z() < 0 ? 1.0f : -1.0f);
  }
  return true;
}

bool hitCylinder(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_best,
                 RayHit& hit) {
  float t_in, t_out;
  Eigen::Vector3f n;
  if (!cylinderEntry(ob, o, d, t_in, t_out, n)) return false;
  if (t_in < t_min || t_in >= t_best) return false;
  hit.t = t_in;
  hit.normal = n;
  return true;
}

bool hitEllipsoid(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_best,
                  RayHit& hit) {
  const Eigen::Vector3f inv = ob.size.cwiseInverse();
  const Eigen::Vector3f oo = (o - ob.center).cwiseProduct(inv), dd = d.cwiseProduct(inv);
  const float a = dd.squaredNorm(), b = oo.dot(dd), c = oo.squaredNorm() - 1.0f;
  const float disc = b * b - a * c;
  if (disc < 0) return false;
  const float t = (-b - std::sqrt(disc)) / a;
  if (t < t_min || t >= t_best) return false;
  hit.t = t;
  hit.normal = ((o + t * d - ob.center).cwiseProduct(inv.cwiseProduct(inv))).normalized();
  return true;
}

// Entry distance of the unit ray into a sphere of radius r (oc: the ray's origin minus the centre),
// -1 if missed.
float sphereEntry(const Eigen::Vector3f& oc, const Eigen::Vector3f& d, float r) {
  const float bb = d.dot(oc), cc = oc.dot(oc) - r * r;
  const float h = bb * bb - cc;
  return h > 0 ? -bb - std::sqrt(h) : -1;
}

// Ray–capsule (segment pa–pb, radius r), after Inigo Quilez's formulation.
bool hitCapsule(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_best,
                RayHit& hit) {
  const float r = ob.size.x();
  const Eigen::Vector3f axis(std::cos(ob.yaw), std::sin(ob.yaw), 0.0f);
  const Eigen::Vector3f pa = ob.center - ob.size.y() * axis, pb = ob.center + ob.size.y() * axis;
  const Eigen::Vector3f ba = pb - pa, oa = o - pa;
  const float baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
  const float a = baba - bard * bard;
  const float b = baba * rdoa - baoa * bard;
  const float c = baba * oaoa - baoa * baoa - r * r * baba;
  const float h = b * b - a * c;
  float t = -1;
  if (h >= 0 && a > 1e-12f) {
    t = (-b - std::sqrt(h)) / a;
    const float y = baoa + t * bard;
    if (y <= 0 || y >= baba) t = sphereEntry((y <= 0) ? oa : Eigen::Vector3f(o - pb), d, r);  // an end cap
  } else if (a <= 1e-12f) {
    t = sphereEntry(oa, d, r);  // along the axis
  }
  if (t < t_min || t >= t_best) return false;
  const Eigen::Vector3f p = o + t * d;
  const float s = std::clamp((p - pa).dot(ba) / baba, 0.0f, 1.0f);
  hit.t = t;
  hit.normal = (p - (pa + s * ba)).normalized();
  return true;
}

// Slabs in the box's own frame (turned by yaw about z).
bool hitBox(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_best,
            RayHit& hit) {
  const float c = std::cos(ob.yaw), s = std::sin(ob.yaw);
  const Eigen::Vector3f rel = o - ob.center;
  const Eigen::Vector3f lo(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
  const Eigen::Vector3f ld(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  float t0 = -std::numeric_limits<float>::infinity(), t1 = std::numeric_limits<float>::infinity();
  int axis = -1;
  float sign = 1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ld[k]) < 1e-12f) {
      if (std::abs(lo[k]) > ob.size[k]) return false;
      continue;
    }
    float a = (-ob.size[k] - lo[k]) / ld[k], b = (ob.size[k] - lo[k]) / ld[k];
    float sg = -1;
    if (a > b) {
      std::swap(a, b);
      sg = 1;
    }
    if (a > t0) {
      t0 = a;
      axis = k;
      sign = sg;
    }
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || axis < 0 || t0 < t_min || t0 >= t_best) return false;
  Eigen::Vector3f ln(0, 0, 0);
  ln[axis] = sign;
  hit.t = t0;
  hit.normal = Eigen::Vector3f(c * ln.x() - s * ln.y(), s * ln.x() + c * ln.y(), ln.z());
  return true;
}

// Blades are spread through the grass volume: the free path to the first blade is exponential
// (`key` and `index` seed it).
bool hitGrass(const SceneObject& ob, const World& world, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
              float t_min, float t_best, std::uint64_t key, std::uint32_t index, RayHit& hit) {
  float t_in, t_out;
  Eigen::Vector3f n;
  if (!cylinderEntry(ob, o, d, t_in, t_out, n)) return false;
  t_in = std::max(t_in, t_min);
  t_out = std::min(t_out, t_best);
  if (t_in >= t_out) return false;
  const float density = ob.grass_height > 0 ? float(world.grassDensity()) : 1.0f;
  const Terrain& T = world.terrain();
  std::uint64_t h = detail::hash3(key, index, 0x67726173ull);
  float t = t_in;
  // Samples above the blades (the volume's top follows the highest ground) are skipped; the cap
  // only bounds the work of a ray skimming a large patch.
  for (int k = 0; k < 32; ++k) {
    h = detail::splitmix64(h);
    const double u = std::max(detail::toUnit(h), 1e-12);
    t += float(-std::log(u) / density);
    if (t >= t_out) return false;
    const Eigen::Vector3f p = o + t * d;
    const float above = p.z() - T.height(p.x(), p.y());
    // Blades of uneven length: a ragged top instead of a flat lid.
    const float top = ob.grass_height * (0.7f + 0.3f * float(detail::toUnit(detail::splitmix64(h ^ 0x746f70ull))));
    if (above > 0 && above < top) {
      hit.t = t;
      h = detail::splitmix64(h);
      const float jx = float(detail::toUnit(h)) - 0.5f, jy = float(detail::toUnit(detail::splitmix64(h))) - 0.5f;
      hit.normal = Eigen::Vector3f(jx, jy, 0.6f).normalized();
      return true;
    }
  }
  return false;
}

}  // namespace

bool RayCaster::castObject(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min,
                           float t_best, std::uint64_t key, std::uint32_t index, RayHit& hit) const {
  bool hit_shape = false;
  switch (ob.shape) {
    case ShapeType::kCylinder: hit_shape = hitCylinder(ob, o, d, t_min, t_best, hit); break;
    case ShapeType::kEllipsoid: hit_shape = hitEllipsoid(ob, o, d, t_min, t_best, hit); break;
    case ShapeType::kCapsule: hit_shape = hitCapsule(ob, o, d, t_min, t_best, hit); break;
    case ShapeType::kBox: hit_shape = hitBox(ob, o, d, t_min, t_best, hit); break;
    case ShapeType::kGrass: hit_shape = hitGrass(ob, world_, o, d, t_min, t_best, key, index, hit); break;
  }
  if (!hit_shape) return false;
  hit.label = ob.label;
  hit.object = std::int32_t(index);
  return true;
}

bool RayCaster::cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_max, std::uint64_t key,
                     RayHit& hit) const {
  return castImpl(o, d, t_min, t_max, key, hit, false);
}

bool RayCaster::occluded(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_max,
                         std::uint64_t key) const {
  RayHit hit;
  return castImpl(o, d, t_min, t_max, key, hit, true);
}

namespace {

// A 2D DDA over the world's object grid: the cells a ray crosses, in ray order, from t_min on.
struct ObjectGridWalk {
  ObjectGridWalk(const World& world, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min)
      : cols(world.gridCols()), rows(world.gridRows()), sx(d.x() > 0 ? 1 : -1), sy(d.y() > 0 ? 1 : -1),
        t_cell(t_min) {
    const double cs = world.cellSize();
    const double gx0 = world.gridX0(), gy0 = world.gridY0();
    const double px = o.x() + t_min * d.x(), py = o.y() + t_min * d.y();
    cx = int(std::floor((px - gx0) / cs));
    cy = int(std::floor((py - gy0) / cs));
    const double inf = std::numeric_limits<double>::infinity();
    tdx = std::abs(d.x()) > 1e-12 ? cs / std::abs(d.x()) : inf;
    tdy = std::abs(d.y()) > 1e-12 ? cs / std::abs(d.y()) : inf;
    tnx = std::abs(d.x()) > 1e-12 ? t_min + ((gx0 + (cx + (sx > 0 ? 1 : 0)) * cs) - px) / d.x() : inf;
    tny = std::abs(d.y()) > 1e-12 ? t_min + ((gy0 + (cy + (sy > 0 ? 1 : 0)) * cs) - py) / d.y() : inf;
  }
  bool inGrid() const { return cx >= 0 && cy >= 0 && cx < cols && cy < rows; }
  // Outside the grid and moving away from it.
  bool leaving() const {
    return (cx < 0 && sx < 0) || (cy < 0 && sy < 0) || (cx >= cols && sx > 0) || (cy >= rows && sy > 0);
  }
  // Where the ray leaves the current cell.
  double cellExit() const { return std::min(tnx, tny); }
  void next() {
    if (tnx < tny) {
      t_cell = tnx;
      tnx += tdx;
      cx += sx;
    } else {
      t_cell = tny;
      tny += tdy;
      cy += sy;
    }
  }

  const int cols, rows, sx, sy;
  int cx = 0, cy = 0;
  double tdx = 0, tdy = 0, tnx = 0, tny = 0;  // cell size along the ray; next x and y boundaries
  double t_cell;                              // where the ray entered the current cell
};

}  // namespace

bool RayCaster::castImpl(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_max, std::uint64_t key,
                         RayHit& hit, bool occlusion) const {
  // Terrain first (a few samples per ray), then the objects only up to the terrain's hit.
  float t_best = t_max;
  bool found = false;
  float tt;
  if (castTerrain(o, d, t_min, t_max, tt)) {
    if (occlusion) return true;
    t_best = tt;
    found = true;
    hit.t = tt;
    hit.object = -1;
  }
  const auto& bounds = world_.bounds();
  const float dxy2 = d.x() * d.x() + d.y() * d.y();
  ObjectGridWalk walk(world_, o, d, t_min);
  for (int it = 0; it < 4096 && !(walk.t_cell >= t_best); ++it, walk.next()) {
    if (!walk.inGrid()) {
      if (walk.leaving()) break;
      continue;
    }
    // The ray's z range within this cell, for culling by height.
    const float t_out = float(std::min(walk.cellExit(), double(t_best)));
    const float za = o.z() + float(walk.t_cell) * d.z(), zb = o.z() + t_out * d.z();
    const float zlo = std::min(za, zb), zhi = std::max(za, zb);
    for (const std::uint32_t* p = world_.cellBegin(walk.cx, walk.cy); p != world_.cellEnd(walk.cx, walk.cy); ++p) {
      const World::ObjectBounds& b = bounds[*p];
      if (b.zmin > zhi) break;  // sorted by zmin: the rest of the cell starts higher still
      if (b.zmax < zlo) continue;
      // Horizontal distance from the object's axis to the ray's line.
      const float rx = b.cx - o.x(), ry = b.cy - o.y();
      const float cross = rx * d.y() - ry * d.x();
      if (cross * cross > b.radius * b.radius * dxy2) continue;
      RayHit h;
      if (castObject(world_.objects()[*p], o, d, t_min, t_best, key, *p, h)) {
        if (occlusion) return true;
        hit = h;
        t_best = h.t;
        found = true;
      }
    }
  }
  if (found && hit.object < 0) {
    // Label and normal of a terrain hit only now, when no object is in front of it.
    const Eigen::Vector3f p = o + hit.t * d;
    hit.label = world_.terrain().labelAt(p.x(), p.y());
    hit.normal = world_.terrain().normal(p.x(), p.y());
  }
  return found;
}

}  // namespace trav_costmap::sim
