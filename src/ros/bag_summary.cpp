// The counts part of trav_dataset's summary: the data set's own counts with what reading the bags found.
#include <string>

#include "trav_costmap/core/string_format.hpp"
#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/dataset/summary.hpp"
#include "trav_costmap/ros/bag_drives.hpp"

namespace trav_costmap::ros_adapter {

namespace {

std::string cloudLine(const Dataset& data, const BagReport& total) {
  return formatString("  clouds: %zu placed, %zu without transform, %zu without labels; gaps: %zu IMU, %zu odometry\n",
                      data.counts.clouds, total.tf_failures, total.unlabelled_clouds, total.imu_gaps, total.odom_gaps);
}

std::string labelMapLine(const LabelMap* label_map, const BagReport& total) {
  if (!label_map) return "";
  return formatString("  label map '%s': %zu ids mapped; %zu points carried an id it does not map (taken as unknown)\n",
                      label_map->name().c_str(), label_map->size(), total.unmapped_points);
}

// Only where a segmenter ran (or was asked to and every frame was skipped).
std::string segmenterLines(const Dataset& data, const BagReport& total) {
  if (total.segmented_frames + total.unmatched_frames + total.bad_frames == 0) return "";
  std::string out = formatString(
      "  segmenter %s: %zu camera frames in %.1f s, %.1f ms per frame (Fast-SCNN, obstacle spreading, "
      "cloud); skipped: %zu without depth or camera_info within %.2f s, %zu refused\n",
      data.segmenter.c_str(), total.segmented_frames, total.segmenter_seconds,
      total.segmented_frames ? 1e3 * total.segmenter_seconds / double(total.segmented_frames) : 0.0,
      total.unmatched_frames, kSyncSlop, total.bad_frames);
  if (total.compared_pixels)
    out += formatString("  segmenter labels agree with the recording's semantic images on %.1f %% of the pixels with a depth return\n",
                        100.0 * double(total.agreeing_pixels) / double(total.compared_pixels));
  return out;
}

}  // namespace

std::string readingSummary(const Dataset& data, const DatasetConfig& config, const BagReport& total,
                           const LabelMap* label_map) {
  return droppedSummary(data, config) + cloudLine(data, total) + imuRateSummary(data, config) +
         labelMapLine(label_map, total) + segmenterLines(data, total) + countsJson(data.counts) + "\n";
}

}  // namespace trav_costmap::ros_adapter
