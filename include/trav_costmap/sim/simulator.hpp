// The off-road simulator: a World in a Bullet dynamics world (heightfield + static mass-0 bodies
// for the solid objects), the Husky-like skid-steer vehicle (Bullet rigid-body chassis with four
// ray-cast spring-damper wheels, a tyre model with longitudinal/lateral friction and a wheel-speed
// controller commanded by (v, ω)), high-grass drag, the RGB-D camera, the IMU, ground-truth
// odometry and the events (collision, rollover, stuck). A fixed physics step on an integer
// nanosecond clock; the same (config, world, commands) gives bit-identical output.
// One Simulator per thread: nothing in it is shared.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/sim/camera.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::sim {

/// IMU sample in imu_link (the URDF's imu_joint; the shipped URDF puts it at base_link): specific
/// force f = Rᵀ(dv/dt − g) at the mount point [m/s²] (≈ +9.81 on z at rest) and angular rate
/// [rad/s], with white noise and a constant bias.
struct ImuSample {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< true orientation of imu_link in odom
};

/// Ground-truth odometry of base_link in the odom (= world) frame.
struct OdometrySample {
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< body frame [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< body frame [rad/s]
  /// The command in force (setCommand, after its clamping): v [m/s] and ω [rad/s]. Against the
  /// true speed above it gives the wheels' slip (core/labels.hpp slipRatio).
  Eigen::Vector2d command = Eigen::Vector2d::Zero();
};

/// kLeftMap: the vehicle drove off the terrain's edge (nothing beyond it holds it up).
enum class EventType : std::uint8_t { kCollision, kRollover, kStuck, kLeftMap };

struct SimEvent {
  std::int64_t stamp_ns = 0;
  EventType type = EventType::kCollision;
  std::uint8_t label = 0;     ///< class of the obstacle hit (collisions)
  std::int32_t object = -1;   ///< index into World::objects() (collisions)
  std::string describe() const;
};

/// Receives the sensor streams as they are produced; the default methods ignore them.
class SensorSink {
 public:
  virtual ~SensorSink() = default;
  virtual void onImu(const ImuSample&) {}
  virtual void onOdometry(const OdometrySample&) {}
  virtual void onCamera(const CameraFrame&) {}
  virtual void onEvent(const SimEvent&) {}
};

struct VehicleState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< base_link in the world
  Eigen::Vector3d linear_velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_velocity_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_body = Eigen::Vector3d::Zero();
  double roll = 0, pitch = 0, yaw = 0;  ///< [rad]
  int wheels_in_contact = 0;
  bool in_high_grass = false;
};

class Simulator {
 public:
  /// Generates the world from `config` (World::generate) and loads the vehicle's URDF.
  /// @throw std::invalid_argument for an invalid config or URDF.
  explicit Simulator(const SimConfig& config);
  /// Uses an explicit world (tests, custom scenes); `config`'s terrain/objects are ignored.
  Simulator(const SimConfig& config, World world);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Where the sensor streams go (not owned; may be null).
  void setSink(SensorSink* sink);
  /// Commanded linear speed [m/s] and yaw rate [rad/s], clamped to the vehicle's limits.
  void setCommand(double v, double omega);
  /// Places the vehicle at rest on the terrain at (x, y) with heading `yaw` (no check: see
  /// placementProblem). Clears the left-the-map and stuck detectors.
  void resetPose(double x, double y, double yaw);
  /// Why the vehicle cannot be placed at (x, y) [m]: a non-finite coordinate, its footprint circle
  /// (half the chassis' diagonal + `margin` [m]) reaching past the map's edge, or overlapping an
  /// impassable object (rock, bush, trunk, fallen trunk; stones and grass are driven over).
  /// Empty when it can.
  std::string placementProblem(double x, double y, double margin = 0.1) const;

  /// One fixed physics step (1 / physics_rate), then the sensors that are due.
  void step();
  /// Steps for `seconds` of simulated time.
  void run(double seconds);

  std::int64_t timeNs() const;
  double time() const { return double(timeNs()) * 1e-9; }
  VehicleState state() const;
  const std::vector<SimEvent>& events() const;
  std::uint64_t cameraFrames() const;

  const SimConfig& config() const;
  const World& world() const;
  const VehicleModel& vehicle() const;
  const RgbdCamera& camera() const;
  const RayCaster& caster() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trav_costmap::sim
