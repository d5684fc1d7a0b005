// The OctoMap node and tree behind SemanticOctoMap (private to core; see
// include/trav_costmap/core/semantic_octomap.hpp). Built after octomap's ColorOcTree: the node adds
// its data to OcTreeNode (copyData, readData/writeData for ".ot" files) and the tree registers its
// type so that octomap::AbstractOcTree::read() can create it from a file.
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include <octomap/OccupancyOcTreeBase.h>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::detail {

class SemanticOcTree;

class SemanticOcTreeNode : public octomap::OcTreeNode {
 public:
  friend class SemanticOcTree;
  using Counts = std::array<std::uint16_t, kNumSemanticClasses>;

  SemanticOcTreeNode() = default;
  SemanticOcTreeNode(const SemanticOcTreeNode& rhs) = default;

  bool operator==(const SemanticOcTreeNode& rhs) const {
    return rhs.value == value && rhs.counts_ == counts_ && rhs.rgb_ == rgb_ && rhs.mean_ == mean_;
  }
  void copyData(const SemanticOcTreeNode& from) {
    octomap::OcTreeNode::copyData(from);
    counts_ = from.counts_;
    rgb_ = from.rgb_;
    mean_ = from.mean_;
    hits_ = from.hits_;
  }

  /// One point's vote: its class (ids outside the table vote unknown), its colour and its position
  /// (running means).
  void addVote(std::uint32_t label, std::uint32_t rgb, const std::array<float, 3>& position);
  /// The mean position of the points that hit the leaf; false when none did (a leaf read from a
  /// .bt file, or cleared to free space before any hit).
  bool meanPosition(std::array<float, 3>& position) const {
    position = mean_;
    return hits_ > 0;
  }
  /// Most votes among the known classes, ties to the smaller id, 0 (unknown) when none.
  std::uint8_t majorityClass() const;
  std::uint32_t meanColour() const {
    return (std::uint32_t{rgb_[0]} << 16) | (std::uint32_t{rgb_[1]} << 8) | rgb_[2];
  }
  const Counts& counts() const { return counts_; }

  std::istream& readData(std::istream& s);
  std::ostream& writeData(std::ostream& s) const;

 private:
  Counts counts_{};
  std::array<std::uint8_t, 3> rgb_{};
  std::array<float, 3> mean_{};  ///< running mean of the hits' positions (map frame) [m]
  std::uint16_t hits_ = 0;  ///< weight of the running means (saturates)
};

class SemanticOcTree : public octomap::OccupancyOcTreeBase<SemanticOcTreeNode> {
 public:
  static constexpr const char* kTreeType = "trav_costmap::SemanticOcTree";

  explicit SemanticOcTree(double resolution);
  SemanticOcTree* create() const override { return new SemanticOcTree(resolution); }
  std::string getTreeType() const override { return kTreeType; }

  /// Children merge into their parent only when occupancy and histograms are equal (OctoMap's rule
  /// looks at occupancy alone and would lose the classes).
  bool isNodeCollapsible(const SemanticOcTreeNode* node) const override;

 private:
  // Registers the tree type with OctoMap's factory once (the pattern of octomap::ColorOcTree).
  class StaticMemberInitializer {
   public:
    StaticMemberInitializer();
    void ensureLinking() {}
  };
  static StaticMemberInitializer registration_;
};

}  // namespace trav_costmap::detail
