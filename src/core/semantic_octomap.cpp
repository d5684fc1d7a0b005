#include "trav_costmap/core/semantic_octomap.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "semantic_octree.hpp"

namespace trav_costmap {
namespace detail {

// ---- node ----------------------------------------------------------------------------------

void SemanticOcTreeNode::addVote(std::uint32_t label, std::uint32_t rgb, const std::array<float, 3>& position) {
  const std::size_t id = isValidClassId(label) ? label : semantic::kUnknown;
  if (counts_[id] == std::numeric_limits<std::uint16_t>::max()) {
    for (auto& c : counts_) c = static_cast<std::uint16_t>(c / 2);  // keeps the ratios
  }
  ++counts_[id];
  if (hits_ < std::numeric_limits<std::uint16_t>::max()) ++hits_;
  const int shifts[3] = {16, 8, 0};
  for (int ch = 0; ch < 3; ++ch) {
    const double v = static_cast<double>((rgb >> shifts[ch]) & 0xffu);
    const double mean = rgb_[ch] + (v - rgb_[ch]) / hits_;
    rgb_[ch] = static_cast<std::uint8_t>(std::lround(std::clamp(mean, 0.0, 255.0)));
    mean_[ch] += (position[ch] - mean_[ch]) / static_cast<float>(hits_);
  }
}

std::uint8_t SemanticOcTreeNode::majorityClass() const {
  std::uint8_t best = semantic::kUnknown;
  std::uint16_t best_count = 0;
  for (std::size_t c = 1; c < kNumSemanticClasses; ++c) {
    if (counts_[c] > best_count) {
      best_count = counts_[c];
      best = static_cast<std::uint8_t>(c);
    }
  }
  return best;
}

std::istream& SemanticOcTreeNode::readData(std::istream& s) {
  s.read(reinterpret_cast<char*>(&value), sizeof(value));
  s.read(reinterpret_cast<char*>(counts_.data()), sizeof(counts_));
  s.read(reinterpret_cast<char*>(rgb_.data()), sizeof(rgb_));
  s.read(reinterpret_cast<char*>(mean_.data()), sizeof(mean_));
  s.read(reinterpret_cast<char*>(&hits_), sizeof(hits_));
  return s;
}

std::ostream& SemanticOcTreeNode::writeData(std::ostream& s) const {
  s.write(reinterpret_cast<const char*>(&value), sizeof(value));
  s.write(reinterpret_cast<const char*>(counts_.data()), sizeof(counts_));
  s.write(reinterpret_cast<const char*>(rgb_.data()), sizeof(rgb_));
  s.write(reinterpret_cast<const char*>(mean_.data()), sizeof(mean_));
  s.write(reinterpret_cast<const char*>(&hits_), sizeof(hits_));
  return s;
}

// ---- tree ----------------------------------------------------------------------------------

SemanticOcTree::SemanticOcTree(double resolution) : OccupancyOcTreeBase<SemanticOcTreeNode>(resolution) {
  registration_.ensureLinking();
}

bool SemanticOcTree::isNodeCollapsible(const SemanticOcTreeNode* node) const {
  if (!nodeChildExists(node, 0)) return false;
  const SemanticOcTreeNode* first = getNodeChild(node, 0);
  if (nodeHasChildren(first)) return false;
  for (unsigned int i = 1; i < 8; ++i) {
    if (!nodeChildExists(node, i)) return false;
    const SemanticOcTreeNode* child = getNodeChild(node, i);
    if (nodeHasChildren(child) || !(*child == *first)) return false;
  }
  return true;
}

SemanticOcTree::StaticMemberInitializer::StaticMemberInitializer() {
  auto* tree = new SemanticOcTree(0.1);  // owned by OctoMap's type registry
  tree->clearKeyRays();
  octomap::AbstractOcTree::registerTreeType(tree);
}

SemanticOcTree::StaticMemberInitializer SemanticOcTree::registration_;

}  // namespace detail

// ---- SemanticOctoMap -------------------------------------------------------------------------

struct SemanticOctoMap::Tree {
  explicit Tree(double resolution) : octree(resolution) {}
  detail::SemanticOcTree octree;
};

namespace {

void requireProbability(double p, const char* name) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument(std::string("SemanticOctoMapConfig: ") + name + " must lie in (0, 1), got " +
                                std::to_string(p));
  }
}

void applyProbabilities(detail::SemanticOcTree& tree, const SemanticOctoMapConfig& c) {
  tree.setProbHit(c.prob_hit);
  tree.setProbMiss(c.prob_miss);
  tree.setClampingThresMin(c.clamp_min);
  tree.setClampingThresMax(c.clamp_max);
}

bool hasExtension(const std::string& path, const std::string& ext) {
  return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

}  // namespace

Eigen::Vector3d gridHalfExtent(const GridGeometry& g) {
  const double hx = std::max(std::abs(g.origin_x), std::abs(g.origin_x + g.size_x));
  const double hy = std::max(std::abs(g.origin_y), std::abs(g.origin_y + g.size_y));
  return {hx, hy, std::max(5.0, hx)};
}

void SemanticOctoMapConfig::validate() const {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw std::invalid_argument("SemanticOctoMapConfig: resolution must be finite and > 0, got " +
                                std::to_string(resolution));
  }
  if (!std::isfinite(max_range)) {
    throw std::invalid_argument("SemanticOctoMapConfig: max_range must be finite (<= 0 for no limit)");
  }
  requireProbability(prob_hit, "prob_hit");
  requireProbability(prob_miss, "prob_miss");
  requireProbability(clamp_min, "clamp_min");
  requireProbability(clamp_max, "clamp_max");
  if (prob_hit <= 0.5) throw std::invalid_argument("SemanticOctoMapConfig: prob_hit must be > 0.5");
  if (prob_miss >= 0.5) throw std::invalid_argument("SemanticOctoMapConfig: prob_miss must be < 0.5");
  if (clamp_min >= clamp_max) {
    throw std::invalid_argument("SemanticOctoMapConfig: clamp_min must be < clamp_max");
  }
}

SemanticOctoMap::SemanticOctoMap(const SemanticOctoMapConfig& config) : config_(config) {
  config_.validate();
  tree_ = std::make_unique<Tree>(config_.resolution);
  applyProbabilities(tree_->octree, config_);
}

SemanticOctoMap::~SemanticOctoMap() = default;
SemanticOctoMap::SemanticOctoMap(SemanticOctoMap&&) noexcept = default;
SemanticOctoMap& SemanticOctoMap::operator=(SemanticOctoMap&&) noexcept = default;

OctoMapInsertStats SemanticOctoMap::insertCloud(const SemanticCloud& cloud_in_map,
                                                const Eigen::Vector3d& sensor_origin) {
  if (!sensor_origin.allFinite()) {
    throw std::invalid_argument("SemanticOctoMap::insertCloud: sensor_origin must be finite");
  }
  OctoMapInsertStats stats;
  const double max_range = config_.max_range > 0.0 ? config_.max_range : -1.0;
  const octomap::point3d origin(static_cast<float>(sensor_origin.x()), static_cast<float>(sensor_origin.y()),
                                static_cast<float>(sensor_origin.z()));
  octomap::Pointcloud scan;
  scan.reserve(cloud_in_map.size());
  for (const auto& p : cloud_in_map) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++stats.skipped_nonfinite;
      continue;
    }
    scan.push_back(p.x, p.y, p.z);
  }
  auto& tree = tree_->octree;
  // discretize: one ray per end cell (many points share one at 300,000 points a frame).
  tree.insertPointCloud(scan, origin, max_range, /*lazy_eval=*/false, /*discretize=*/true);
  for (const auto& p : cloud_in_map) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const octomap::point3d end(p.x, p.y, p.z);
    if (max_range > 0.0 && (end - origin).norm() > max_range) {
      ++stats.beyond_range;
      continue;
    }
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(end, key)) continue;
    if (auto* node = tree.search(key)) {
      node->addVote(p.label, p.rgba & 0xffffffu, {p.x, p.y, p.z});
      ++stats.inserted;
    }
  }
  return stats;
}

SemanticCloud SemanticOctoMap::extractCloud(const Eigen::Vector3d& centre,
                                            const Eigen::Vector3d& half_extent) const {
  if (!centre.allFinite() || !half_extent.allFinite() || (half_extent.array() < 0.0).any()) {
    throw std::invalid_argument(
        "SemanticOctoMap::extractCloud: centre must be finite and half_extent finite and >= 0");
  }
  const auto& tree = tree_->octree;
  const Eigen::Vector3d lo = centre - half_extent, hi = centre + half_extent;
  const octomap::point3d bmin(static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z()));
  const octomap::point3d bmax(static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z()));
  SemanticCloud out;
  for (auto it = tree.begin_leafs_bbx(bmin, bmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
    SemanticPoint p;
    std::array<float, 3> mean{};
    const bool hit = it->meanPosition(mean);
    p.x = hit ? mean[0] : static_cast<float>(c.x());
    p.y = hit ? mean[1] : static_cast<float>(c.y());
    p.z = hit ? mean[2] : static_cast<float>(c.z());
    p.label = it->majorityClass();
    p.rgba = packedColor(p.label);
    out.push_back(p);
  }
  return out;
}

SemanticCloud SemanticOctoMap::accumulate(const SemanticCloud& cloud_in_levelled,
                                          const Eigen::Isometry3d& odom_from_levelled,
                                          const Eigen::Vector3d& sensor_in_levelled,
                                          const Eigen::Vector3d& half_extent, OctoMapInsertStats* stats) {
  SemanticCloud in_odom = cloud_in_levelled;
  const Eigen::Isometry3f T = odom_from_levelled.cast<float>();
  for (auto& p : in_odom) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    p.getVector3fMap() = T * p.getVector3fMap();
  }
  const OctoMapInsertStats s = insertCloud(in_odom, odom_from_levelled * sensor_in_levelled);
  if (stats != nullptr) *stats = s;
  return localCloud(odom_from_levelled, half_extent);
}

SemanticCloud SemanticOctoMap::localCloud(const Eigen::Isometry3d& odom_from_levelled,
                                          const Eigen::Vector3d& half_extent) const {
  // The levelled frame is gravity aligned like odom: an axis-aligned box in odom around the robot,
  // rotated by the yaw, covers the levelled box; keep the points inside the latter.
  const Eigen::Vector3d centre = odom_from_levelled.translation();
  const Eigen::Vector3d reach(half_extent.head<2>().norm(), half_extent.head<2>().norm(), half_extent.z());
  SemanticCloud local = extractCloud(centre, reach);
  const Eigen::Isometry3f back = odom_from_levelled.inverse().cast<float>();
  const Eigen::Array3f lim = half_extent.cast<float>().array();
  std::size_t k = 0;
  for (auto& p : local.points) {
    const Eigen::Vector3f q = back * p.getVector3fMap();
    if ((q.array().abs() > lim).any()) continue;
    p.getVector3fMap() = q;
    local.points[k++] = p;
  }
  local.points.resize(k);
  local.width = static_cast<std::uint32_t>(k);
  local.height = 1;
  return local;
}

void SemanticOctoMap::write(const std::string& path) const {
  bool ok = false;
  if (hasExtension(path, ".ot")) {
    ok = tree_->octree.write(path);
  } else if (hasExtension(path, ".bt")) {
    ok = tree_->octree.writeBinaryConst(path);
  } else {
    throw std::runtime_error("SemanticOctoMap::write: '" + path + "' must end in .ot or .bt");
  }
  if (!ok) throw std::runtime_error("SemanticOctoMap::write: could not write '" + path + "'");
}

SemanticOctoMap SemanticOctoMap::read(const std::string& path, const SemanticOctoMapConfig& config) {
  if (!std::ifstream(path).good()) {
    throw std::runtime_error("SemanticOctoMap::read: cannot open '" + path + "'");
  }
  SemanticOctoMap map(config);
  if (hasExtension(path, ".bt")) {
    if (!map.tree_->octree.readBinary(path)) {
      throw std::runtime_error("SemanticOctoMap::read: '" + path + "' is not an OctoMap binary (.bt) file");
    }
  } else if (hasExtension(path, ".ot")) {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    auto* tree = dynamic_cast<detail::SemanticOcTree*>(any.get());
    if (tree == nullptr) {
      throw std::runtime_error("SemanticOctoMap::read: '" + path + "' holds no " +
                               std::string(detail::SemanticOcTree::kTreeType) + " (tree type: " +
                               (any ? any->getTreeType() : std::string("unreadable")) + ")");
    }
    map.tree_ = std::make_unique<Tree>(tree->getResolution());
    map.tree_->octree.swapContent(*tree);
  } else {
    throw std::runtime_error("SemanticOctoMap::read: '" + path + "' must end in .ot or .bt");
  }
  map.config_.resolution = map.tree_->octree.getResolution();
  applyProbabilities(map.tree_->octree, map.config_);
  return map;
}


std::size_t SemanticOctoMap::numOccupiedLeaves() const {
  const auto& tree = tree_->octree;
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) n += tree.isNodeOccupied(*it);
  return n;
}

bool SemanticOctoMap::leafAt(const Eigen::Vector3d& point, std::uint32_t& rgb, std::uint32_t& label,
                             bool& occupied) const {
  const auto* node = tree_->octree.search(point.x(), point.y(), point.z());
  if (node == nullptr) return false;
  rgb = node->meanColour();
  label = node->majorityClass();
  occupied = tree_->octree.isNodeOccupied(node);
  return true;
}

void SemanticOctoMap::clear() { tree_->octree.clear(); }

}  // namespace trav_costmap
