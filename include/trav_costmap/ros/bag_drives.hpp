// Rosbags of drives → a DatasetBuilder (trav_dataset; launch_docs/method.md §3–§7). One bag is one
// drive (two under SemanticsChoice::kMix). Each bag is read in two passes: the first takes /tf and
// /tf_static, the odometry, the reference speed of the traction term and the IMU messages; the IMU's
// specific force is rotated into the base frame (with the bag's transform for the IMU's frame, or a
// given mounting) and gravity is checked to point up there. The second pass places the semantic
// clouds in the odometry frame through tf: the recorded clouds (truth), or clouds the segmenter
// builds from each colour image with the depth image and camera_info nearest to its stamp
// (segmenter). Bags that cannot be opened or lack a needed topic are skipped with a message;
// messages on faults in a bag (gaps, out-of-order stamps, malformed clouds, missing transforms) name
// the drive and the stamp, and the drive is still used. Every message goes to standard error.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/semantics.hpp"

namespace trav_costmap::ros_adapter {

/// The topics a drive is read from, and the frame its clouds are placed in.
struct BagTopics {
  std::string cloud = "/camera/depth/points";  ///< sensor_msgs/PointCloud2 with x, y, z, rgb, label
  std::string imu = "/imu/data";               ///< sensor_msgs/Imu
  std::string odom = "/odom";                  ///< nav_msgs/Odometry, pose in odom_frame, twist in the base frame
  std::string odom_frame = "odom";             ///< the frame clouds are placed in through /tf
  // The camera's streams, for the segmenter.
  std::string rgb = "/camera/color/image_raw";     ///< sensor_msgs/Image rgb8, bgr8, rgba8 or bgra8
  std::string depth = "/camera/depth/image_raw";   ///< registered, sensor_msgs/Image 32FC1 [m] or 16UC1 [mm]
  std::string info = "/camera/color/camera_info";  ///< sensor_msgs/CameraInfo of the colour image
  /// A mono8 image of true classes where the bag has one, only to report how often the segmenter's
  /// labels agree with it.
  std::string truth_image = "/camera/semantic/image_raw";
  /// The slip's reference speed: a command (geometry_msgs/Twist or TwistStamped) or wheel odometry
  /// (nav_msgs/Odometry); linear.x is used.
  std::string reference = "/cmd_vel";
};

/// The segmenter drives' settings (SemanticsChoice::kSegmenter or kMix).
struct SegmenterSettings {
  std::string weights;                  ///< Fast-SCNN weights file
  int threads = 1;                      ///< inference threads per bag being read
  double principal_point_offset = 0.0;  ///< [px] added to camera_info's cx and cy
};

/// How every drive is read.
struct BagReading {
  BagTopics topics;
  /// The robot's base frame, z up: the IMU's specific force is rotated into it and a_z is its
  /// vertical component there.
  std::string base_frame = "base_link";
  /// The IMU frame's orientation in the base frame as "ROLL,PITCH,YAW" [deg, fixed axes x-y-z], for
  /// a bag without a transform for it; when set it overrides the bag's tf.
  std::optional<std::string> imu_rotation;
  DatasetConfig config;                 ///< each drive's own builder is made with it
  const LabelMap* label_map = nullptr;  ///< maps the clouds' label ids onto the class table; null: ids are classes
  SemanticsChoice semantics = SemanticsChoice::kTruth;
  SegmenterSettings segmenter;          ///< used when `semantics` needs the segmenter
  /// Bags read at once, one thread each; the data set is the same for every count.
  std::size_t jobs = 1;
};

/// What reading the bags found. readDrives returns every field summed over the drives except
/// clouds, imu, odom and reference, which it leaves at 0 (the data set's own counts have the clouds
/// and the reference speeds; with jobs > 1 each drive's line gives its clouds, IMU and odometry).
struct BagReport {
  std::size_t clouds = 0, imu = 0, odom = 0, tf_failures = 0, unlabelled_clouds = 0, unmapped_points = 0;
  std::size_t imu_gaps = 0, odom_gaps = 0;
  std::size_t reference = 0;  ///< reference speed samples (BagTopics::reference)
  /// Segmenter drives: colour images turned into clouds, the time that took, and the images skipped
  /// (no depth image or camera_info near their stamp, or a frame the segmenter refused).
  std::size_t segmented_frames = 0, unmatched_frames = 0, bad_frames = 0;
  double segmenter_seconds = 0.0;
  /// Where the recording has a semantic image (trav_sim's true classes): pixels with a depth return
  /// compared with the segmenter's labels, and how many agree.
  std::size_t compared_pixels = 0, agreeing_pixels = 0;
};

/// Frames of the camera's streams are matched by stamp: the depth image and camera_info nearest to
/// the colour image's, within this (the segmentation node's default sync_slop) [s].
constexpr double kSyncSlop = 0.05;

/// Reads `bags` into `builder`, one drive per bag and semantics (SemanticsChoice::kMix: the truth
/// drive, then the segmenter drive), appended in bag order; each drive's samples are cut in a
/// builder of its own and appended to `builder`. With `how.jobs` > 1 the bags are read in parallel,
/// each drive's messages printed together once it is done; otherwise they are printed as they
/// come, with progress. `skipped` goes up by one for each bag that does not open or lacks a needed
/// topic (not read), and for each drive that rosbag failed on while reading (what was read before
/// the failure is kept).
/// @throw std::invalid_argument for a topic of the wrong type (the reference speed's included), an
///        IMU whose mounting is not known (no transform to the base frame and no `imu_rotation`, or
///        `imu_rotation` not ROLL,PITCH,YAW), or gravity not up in the base frame; any other
///        failure of a drive is rethrown as well. After a failure no further bag is started.
BagReport readDrives(const std::vector<std::string>& bags, const BagReading& how, DatasetBuilder& builder,
                     std::size_t& skipped);

/// The counts part of trav_dataset's summary (dataset/summary.hpp's lines with the bags' among them):
/// droppedSummary; the clouds placed (`data`'s count), without transform or labels, and the IMU and
/// odometry gaps (`total`'s); imuRateSummary; the label map's unmapped points (with a `label_map`);
/// the segmenter's frames, time and skips, and its agreement with the recording's semantic images
/// (where it ran); and countsJson. Whole lines, each ending in '\n'.
std::string readingSummary(const Dataset& data, const DatasetConfig& config, const BagReport& total,
                           const LabelMap* label_map);

}  // namespace trav_costmap::ros_adapter
