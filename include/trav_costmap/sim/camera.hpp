// The simulated RGB-D camera (D435-like by default): pinhole rays cast by RayCaster give the depth
// image (z along the optical axis, with noise growing with z²), an RGB image (a natural albedo per
// class, varied per object and by surface texture, lit by a per-seed sun with cast shadows and sky
// light, per-frame exposure and pixel noise: hard enough that segmentation is not a colour lookup), the semantic image (class ids) and the coloured semantic
// point cloud in the robot frame (base_link, REP-103).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/sim/ray_caster.hpp"
#include "trav_costmap/sim/sim_config.hpp"

namespace trav_costmap::sim {

struct CameraFrame {
  std::int64_t stamp_ns = 0;   ///< simulation clock [ns]
  std::uint64_t index = 0;     ///< frame counter
  int width = 0, height = 0;   ///< [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pinhole intrinsics [px] (optical frame: z forward, x right, y down)
  std::vector<std::uint8_t> rgb;       ///< width·height·3, row-major, RGB order
  std::vector<float> depth;            ///< width·height, z [m]; 0 where nothing returned in range
  std::vector<std::uint8_t> semantic;  ///< width·height class ids; 0 (unknown) where no return
  SemanticCloud cloud;                 ///< valid returns in base_link; rgb = class display colour, label = class
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();    ///< robot pose at capture
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();   ///< camera_link in base_link (x forward)
};

/// Rotation from the optical frame (z forward, x right, y down) to camera_link (x forward, z up).
Eigen::Matrix3d opticalToLink();

class RgbdCamera {
 public:
  /// @throw std::invalid_argument for an invalid config (zero rays, bad field of view or range).
  RgbdCamera(const CameraConfig& config, const Eigen::Isometry3d& base_from_camera, std::uint64_t seed);

  const CameraConfig& config() const { return config_; }
  const Eigen::Isometry3d& mount() const { return base_from_camera_; }

  /// Renders one frame of `world` seen from the robot pose `world_from_base`. Deterministic in
  /// (seed, frame.index, pose). Reuses `frame`'s buffers.
  void render(const RayCaster& caster, const World& world, const Eigen::Isometry3d& world_from_base,
              std::int64_t stamp_ns, std::uint64_t index, CameraFrame& frame) const;

 private:
  CameraConfig config_;
  Eigen::Isometry3d base_from_camera_;
  std::uint64_t seed_;
  double fx_, fy_, cx_, cy_;
  /// What every pixel of one frame shares (camera pose, exposure, noise keys); camera.cpp.
  struct FrameView;
  /// Colour of a hit at world point `p` into px[0..2].
  void shade(const RayCaster& caster, const Eigen::Vector3f& p, const RayHit& hit, std::uint64_t key, float exposure,
             std::uint8_t* px) const;
  /// Sets `f`'s stamp, intrinsics and poses and clears its images and cloud to this camera's size.
  void startFrame(const Eigen::Isometry3d& world_from_base, std::int64_t stamp_ns, std::uint64_t index,
                  CameraFrame& f) const;
  /// Renders pixels [i0, i1) into `f`'s images and their points, in pixel order, into `points`.
  void renderPixels(const RayCaster& caster, const FrameView& view, std::size_t i0, std::size_t i1, CameraFrame& f,
                    SemanticCloud::VectorType& points) const;
  /// Renders every pixel, on config_.threads threads, into `f` (the cloud in pixel order).
  void renderAllPixels(const RayCaster& caster, const FrameView& view, CameraFrame& f) const;
  Eigen::Vector3f sun_;                    // unit vector towards the sun, world frame (per seed)
  std::vector<Eigen::Vector3f> rays_opt_;  // per pixel, optical frame, z = 1
  // Tables instead of per-pixel transcendental calls: the caster's budget is ~300 ns per ray.
  std::vector<float> texture_;   // kTex × kTex smooth noise in [-1, 1], tiled over the world
  std::vector<float> gaussian_;  // kGauss standard normal samples, picked by a per-pixel hash
  static constexpr int kTex = 256, kGauss = 4096;
};

}  // namespace trav_costmap::sim
