// Image files of a simulated drive (trav_sim --image-dir, --ground-truth): each camera frame as an
// RGB and a class-id PNG, the segmentation training data (training/train_segmentation.py), and the
// world's ground truth as pictures.
#pragma once

#include <cstddef>
#include <string>

#include "trav_costmap/sim/simulator.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::sim {

/// Forwards every stream to another sink and writes each camera frame as
/// <dir>/<prefix>_<frame index, 6 digits>_rgb.png (8-bit RGB) and ..._label.png (8-bit class ids).
class ImagePairSink : public SensorSink {
 public:
  /// `next` (not owned; may be null) gets every stream. `dir` must exist; an empty `dir` writes no
  /// images.
  ImagePairSink(SensorSink* next, std::string dir, std::string prefix);

  void onImu(const ImuSample& s) override;
  void onOdometry(const OdometrySample& s) override;
  void onEvent(const SimEvent& e) override;
  /// @throw std::runtime_error naming trav_sim and the file when a PNG cannot be written.
  void onCamera(const CameraFrame& f) override;

  /// Image pairs written so far.
  std::size_t images() const { return images_; }

 private:
  SensorSink* next_;
  std::string dir_, prefix_;
  std::size_t images_ = 0;
};

/// Writes `truth` as <prefix>_label.png (class ids, 8 bit), <prefix>_traversable.png (255
/// traversable, 0 not) and <prefix>_semantic.png (the class table's colours). Image row 0 is the
/// grid's row 0 (the map's south edge), column 0 its column 0 (the west edge).
/// @throw std::runtime_error naming trav_sim and the file when a PNG cannot be written.
void writeGroundTruthImages(const GroundTruthGrid& truth, const std::string& prefix);

}  // namespace trav_costmap::sim
