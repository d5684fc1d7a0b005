// Fast ray casting against the World (see ray_caster.hpp for the method).
#include "trav_costmap/sim/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "random.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

RayCaster::RayCaster(const World& world) : world_(world) {}

bool RayCaster::castTerrain(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min, float t_max,
                            float& t_out) const {
  const Terrain& T = world_.terrain();
  const float dxy = std::sqrt(d.x() * d.x() + d.y() * d.y());
  const float top = T.maxHeight();
  const float x0 = float(T.x0()), y0 = float(T.y0()), ts = T.tileSize(), inv_ts = 1.0f / ts;
  const float xmax = float(T.xMax()), ymax = float(T.yMax());
  const float inv_dx = std::abs(d.x()) > 1e-9f ? 1.0f / d.x() : std::numeric_limits<float>::infinity();
  const float inv_dy = std::abs(d.y()) > 1e-9f ? 1.0f / d.y() : std::numeric_limits<float>::infinity();
  auto f = [&](float t) { return o.z() + t * d.z() - T.height(o.x() + t * d.x(), o.y() + t * d.y()); };
  constexpr float kEps = 2e-3f, kMinStep = 0.01f;
  const float cell_len = dxy > 1e-6f ? float(T.resolution()) / dxy : 1e9f;
  float t = t_min;
  float ft = f(t);
  bool ft_valid = true;  // ft is f(t); false after a skip moved t without sampling
  if (ft <= 0) {
    t_out = t;
    return true;
  }
  const float ss = T.superTileSize(), inv_ss = 1.0f / ss;
  // Exit distance of the ray from the square cell of size `size` holding (px, py).
  auto cellExit = [&](float px, float py, float size, float inv_size) {
    const int ci = int((px - x0) * inv_size), cj = int((py - y0) * inv_size);
    const float bx = x0 + float(d.x() > 0 ? ci + 1 : ci) * size, by = y0 + float(d.y() > 0 ? cj + 1 : cj) * size;
    return std::min((bx - o.x()) * inv_dx, (by - o.y()) * inv_dy);
  };
  // Tile by tile: skip a tile the ray passes above; inside a tile, steps bounded by the tile's
  // gradient never overshoot the surface (a Lipschitz march), so they converge in a few steps.
  for (int tiles = 0; tiles < 100000 && t < t_max; ++tiles) {
    const float px = o.x() + t * d.x(), py = o.y() + t * d.y(), z = o.z() + t * d.z();
    if (px < x0 || py < y0 || px > xmax || py > ymax) return false;
    if (d.z() >= 0 && z > top) return false;
    {
      const int si = std::min(int((px - x0) * inv_ss), T.superTilesX() - 1);
      const int sj = std::min(int((py - y0) * inv_ss), T.superTilesY() - 1);
      const float smax = T.superMaxHeight(si, sj);
      if (z > smax) {
        float s_exit = cellExit(px, py, ss, inv_ss);
        if (!(s_exit > t)) s_exit = t;
        s_exit = s_exit + 1e-4f;
        const float t_down = d.z() < 0 ? t + (z - smax) / -d.z() : std::numeric_limits<float>::infinity();
        const float t_next = std::min(s_exit, t_down);
        if (t_next > t + 1e-3f) {  // skip above the whole super tile (or down to its top)
          t = t_next;
          ft_valid = false;
          continue;
        }
      }
    }
    const int ti = std::min(int((px - x0) * inv_ts), T.tilesX() - 1);
    const int tj = std::min(int((py - y0) * inv_ts), T.tilesY() - 1);
    const float bx = x0 + (d.x() > 0 ? ti + 1 : ti) * ts, by = y0 + (d.y() > 0 ? tj + 1 : tj) * ts;
    float t_exit = std::min((bx - o.x()) * inv_dx, (by - o.y()) * inv_dy);
    if (!(t_exit > t)) t_exit = t;  // on the boundary: the nudge below moves on
    t_exit = std::min(t_exit + 1e-4f, t_max);
    const float hmax = T.tileMaxHeight(ti, tj);
    float ts0 = t;
    if (z > hmax) {
      if (d.z() >= 0) {
        t = t_exit;
        ft_valid = false;
        continue;
      }
      ts0 = t + (z - hmax) / -d.z();
      if (ts0 >= t_exit) {
        t = t_exit;
        ft_valid = false;
        continue;
      }
    }
    const float rate = T.tileGradient(ti, tj) * dxy - d.z();
    float tc = ts0, fc = (tc == t && ft_valid) ? ft : f(tc);
    float tp = -1, fp = 0;  // previous sample in this tile
    bool next_tile = false;
    while (!next_tile) {
      if (fc < kEps) {
        t_out = tc;
        return true;
      }
      float step = rate > 0 ? std::max(fc / rate, kMinStep) : (t_exit - tc);
      // Where the ground approaches steadily, jump to the secant's root, at most one cell ahead:
      // within one cell the surface is two planes, so nothing is skipped but a sliver of a ridge,
      // and an overshoot is caught by the sign change below.
      if (tp >= 0 && fp > fc) {
        const float secant = fc * (tc - tp) / (fp - fc);
        step = std::max(step, std::min(secant, cell_len));
      }
      tp = tc;
      fp = fc;
      float tn = tc + step;
      if (tn >= t_exit) {
        tn = t_exit;
        next_tile = true;
      }
      const float fn = f(tn);
      if (fn <= 0) {
        // The surface lies between tc and tn: regula falsi (Illinois) until the bracket is small.
        float a = tc, fa = fc, b = tn, fb = fn;
        int side = 0;
        for (int k = 0; k < 20 && b - a > 2e-3f; ++k) {
          const float m = a + (b - a) * fa / (fa - fb);
          const float fm = f(m);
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
        t_out = a + (b - a) * fa / (fa - fb);
        return true;
      }
      tc = tn;
      fc = fn;
    }
    if (tc >= t_max) return false;
    t = tc;
    ft = fc;
    ft_valid = true;
  }
  return false;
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

}  // namespace

bool RayCaster::castObject(const SceneObject& ob, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_min,
                           float t_best, std::uint64_t key, std::uint32_t index, RayHit& hit) const {
  switch (ob.shape) {
    case ShapeType::kCylinder: {
      float t_in, t_out;
      Eigen::Vector3f n;
      if (!cylinderEntry(ob, o, d, t_in, t_out, n)) return false;
      if (t_in < t_min || t_in >= t_best) return false;
      hit.t = t_in;
      hit.normal = n;
      break;
    }
    case ShapeType::kEllipsoid: {
      const Eigen::Vector3f inv = ob.size.cwiseInverse();
      const Eigen::Vector3f oo = (o - ob.center).cwiseProduct(inv), dd = d.cwiseProduct(inv);
      const float a = dd.squaredNorm(), b = oo.dot(dd), c = oo.squaredNorm() - 1.0f;
      const float disc = b * b - a * c;
      if (disc < 0) return false;
      const float t = (-b - std::sqrt(disc)) / a;
      if (t < t_min || t >= t_best) return false;
      hit.t = t;
      hit.normal = ((o + t * d - ob.center).cwiseProduct(inv.cwiseProduct(inv))).normalized();
      break;
    }
    case ShapeType::kCapsule: {
      // Ray–capsule (segment pa–pb, radius r), after Inigo Quilez's formulation.
      const float r = ob.size.x();
      const Eigen::Vector3f axis(std::cos(ob.yaw), std::sin(ob.yaw), 0.0f);
      const Eigen::Vector3f pa = ob.center - ob.size.y() * axis, pb = ob.center + ob.size.y() * axis;
      const Eigen::Vector3f ba = pb - pa, oa = o - pa;
      const float baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
      const float a = baba - bard * bard;
      const float b = baba * rdoa - baoa * bard;
      const float c = baba * oaoa - baoa * baoa - r * r * baba;
      float h = b * b - a * c;
      float t = -1;
      if (h >= 0 && a > 1e-12f) {
        t = (-b - std::sqrt(h)) / a;
        const float y = baoa + t * bard;
        if (y <= 0 || y >= baba) {
          const Eigen::Vector3f oc = (y <= 0) ? oa : Eigen::Vector3f(o - pb);
          const float bb = d.dot(oc), cc = oc.dot(oc) - r * r;
          h = bb * bb - cc;
          t = h > 0 ? -bb - std::sqrt(h) : -1;
        }
      } else if (a <= 1e-12f) {
        const Eigen::Vector3f oc = oa;
        const float bb = d.dot(oc), cc = oc.dot(oc) - r * r;
        h = bb * bb - cc;
        t = h > 0 ? -bb - std::sqrt(h) : -1;
      }
      if (t < t_min || t >= t_best) return false;
      const Eigen::Vector3f p = o + t * d;
      const float s = std::clamp((p - pa).dot(ba) / baba, 0.0f, 1.0f);
      hit.t = t;
      hit.normal = (p - (pa + s * ba)).normalized();
      break;
    }
    case ShapeType::kBox: {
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
      break;
    }
    case ShapeType::kGrass: {
      float t_in, t_out;
      Eigen::Vector3f n;
      if (!cylinderEntry(ob, o, d, t_in, t_out, n)) return false;
      t_in = std::max(t_in, t_min);
      t_out = std::min(t_out, t_best);
      if (t_in >= t_out) return false;
      // Blades are spread through the volume: the free path to the first blade is exponential.
      const float density = ob.grass_height > 0 ? float(world_.grassDensity()) : 1.0f;
      const Terrain& T = world_.terrain();
      std::uint64_t h = detail::hash3(key, index, 0x67726173ull);
      float t = t_in;
      bool blade = false;
      // Samples above the blades (the volume's top follows the highest ground) are skipped; the
      // cap only bounds the work of a ray skimming a large patch.
      for (int k = 0; k < 32 && !blade; ++k) {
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
          blade = true;
        }
      }
      if (!blade) return false;
      break;
    }
  }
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
  // 2D DDA over the object grid, from t_min to the best hit so far.
  const double cs = world_.cellSize();
  const int cols = world_.gridCols(), rows = world_.gridRows();
  const double gx0 = world_.gridX0(), gy0 = world_.gridY0();
  const double px = o.x() + t_min * d.x(), py = o.y() + t_min * d.y();
  int cx = int(std::floor((px - gx0) / cs)), cy = int(std::floor((py - gy0) / cs));
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = std::abs(d.x()) > 1e-12 ? cs / std::abs(d.x()) : inf;
  const double tdy = std::abs(d.y()) > 1e-12 ? cs / std::abs(d.y()) : inf;
  double tnx = std::abs(d.x()) > 1e-12 ? t_min + ((gx0 + (cx + (sx > 0 ? 1 : 0)) * cs) - px) / d.x() : inf;
  double tny = std::abs(d.y()) > 1e-12 ? t_min + ((gy0 + (cy + (sy > 0 ? 1 : 0)) * cs) - py) / d.y() : inf;
  double t_cell = t_min;
  const auto& bounds = world_.bounds();
  const float dxy2 = d.x() * d.x() + d.y() * d.y();
  for (int it = 0; it < 4096; ++it) {
    if (t_cell >= t_best) break;
    if (cx >= 0 && cy >= 0 && cx < cols && cy < rows) {
      // The ray's z range within this cell, for culling by height.
      const float t_out = float(std::min(std::min(tnx, tny), double(t_best)));
      const float za = o.z() + float(t_cell) * d.z(), zb = o.z() + t_out * d.z();
      const float zlo = std::min(za, zb), zhi = std::max(za, zb);
      for (const std::uint32_t* p = world_.cellBegin(cx, cy); p != world_.cellEnd(cx, cy); ++p) {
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
    } else if ((cx < 0 && sx < 0) || (cy < 0 && sy < 0) || (cx >= cols && sx > 0) || (cy >= rows && sy > 0)) {
      break;
    }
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
  if (found && hit.object < 0) {
    // Label and normal of a terrain hit only now, when no object is in front of it.
    const Eigen::Vector3f p = o + hit.t * d;
    hit.label = world_.terrain().labelAt(p.x(), p.y());
    hit.normal = world_.terrain().normal(p.x(), p.y());
  }
  return found;
}

}  // namespace trav_costmap::sim
