#include "trav_costmap/core/global_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "grid_features_common.hpp"
#include "trav_costmap/core/checks.hpp"

namespace trav_costmap {
namespace {
// Voxel indices are packed into 21 bits each (±1,048,576 voxels, ±52 km at 5 cm).
constexpr std::int64_t kBias = 1 << 20;
constexpr std::int64_t kMask = (1 << 21) - 1;
}  // namespace

void GlobalMapConfig::validate() const {
  requirePositive(voxel_size, "GlobalMapConfig: voxel_size [m]");
  if (std::isnan(max_height)) throw std::invalid_argument("GlobalMapConfig: max_height is NaN");
}

GlobalMap::GlobalMap(const GlobalMapConfig& config) : config_(config) { config_.validate(); }

std::uint64_t GlobalMap::key3(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>((i + kBias) & kMask) << 42) |
         (static_cast<std::uint64_t>((j + kBias) & kMask) << 21) |
         static_cast<std::uint64_t>((k + kBias) & kMask);
}

std::uint64_t GlobalMap::key2(std::int64_t i, std::int64_t j) { return key3(i, j, 0) >> 21; }

std::size_t GlobalMap::insert(const SemanticCloud& cloud, const Eigen::Isometry3d& map_from_robot) {
  const double inv = 1.0 / config_.voxel_size;
  const double limit = kBias - 1;
  std::size_t inserted = 0;
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (p.z > config_.max_height) continue;
    const Eigen::Vector3d q = map_from_robot * Eigen::Vector3d(p.x, p.y, p.z);
    const double fi = std::floor(q.x() * inv), fj = std::floor(q.y() * inv), fk = std::floor(q.z() * inv);
    if (std::abs(fi) > limit || std::abs(fj) > limit || std::abs(fk) > limit) continue;
    const auto i = static_cast<std::int64_t>(fi), j = static_cast<std::int64_t>(fj),
               k = static_cast<std::int64_t>(fk);
    auto [it, fresh] = voxel_of_key_.try_emplace(key3(i, j, k), static_cast<std::uint32_t>(voxels_.size()));
    if (fresh) {
      voxels_.emplace_back();
      column_voxels_[key2(i, j)].push_back(it->second);
    }
    Voxel& v = voxels_[it->second];
    v.sx += q.x(); v.sy += q.y(); v.sz += q.z();
    const auto rgb = detail::unpackRgb(p.rgba);
    v.r += rgb[0]; v.g += rgb[1]; v.b += rgb[2];
    ++v.n;
    ++v.classes[isValidClassId(p.label) ? p.label : semantic::kUnknown];
    ++inserted;
  }
  inserted_points_ += inserted;
  return inserted;
}

SemanticPoint GlobalMap::toPoint(const Voxel& v) const {
  SemanticPoint p;
  const double n = v.n;
  p.x = static_cast<float>(v.sx / n);
  p.y = static_cast<float>(v.sy / n);
  p.z = static_cast<float>(v.sz / n);
  const auto c = [n](double s) { return static_cast<std::uint32_t>(std::lround(s / n)) & 0xffu; };
  p.rgba = (c(v.r) << 16) | (c(v.g) << 8) | c(v.b);
  p.label = static_cast<std::uint32_t>(detail::majorityClass(v.classes.data()));
  return p;
}

SemanticCloud GlobalMap::queryBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  SemanticCloud out;
  if (!(lo.array() <= hi.array()).all() || !lo.allFinite() || !hi.allFinite()) return out;
  const double inv = 1.0 / config_.voxel_size;
  // A voxel's centroid lies inside its voxel, so only voxels whose cell overlaps the box can match.
  const auto i0 = static_cast<std::int64_t>(std::floor(lo.x() * inv)),
             i1 = static_cast<std::int64_t>(std::floor(hi.x() * inv));
  const auto j0 = static_cast<std::int64_t>(std::floor(lo.y() * inv)),
             j1 = static_cast<std::int64_t>(std::floor(hi.y() * inv));
  const bool scan_columns = static_cast<double>(i1 - i0 + 1) * static_cast<double>(j1 - j0 + 1) <
                            static_cast<double>(column_voxels_.size());
  auto take = [&](const Voxel& v) {
    const double n = v.n;
    const Eigen::Vector3d c(v.sx / n, v.sy / n, v.sz / n);
    if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) out.push_back(toPoint(v));
  };
  if (scan_columns) {
    for (std::int64_t i = i0; i <= i1; ++i) {
      for (std::int64_t j = j0; j <= j1; ++j) {
        const auto it = column_voxels_.find(key2(i, j));
        if (it == column_voxels_.end()) continue;
        for (std::uint32_t vi : it->second) take(voxels_[vi]);
      }
    }
  } else {
    for (const auto& v : voxels_) take(v);
  }
  return out;
}

void GlobalMap::clear() {
  voxels_.clear();
  voxel_of_key_.clear();
  column_voxels_.clear();
  inserted_points_ = 0;
}

}  // namespace trav_costmap
