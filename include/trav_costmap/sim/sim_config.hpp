// Every parameter of the off-road simulator in one place: terrain, objects, vehicle dynamics,
// sensors, physics and routes. A scene is fully described by (preset, seed) plus an optional YAML
// override file: the preset is config/scenes/<preset>.yaml, applied over the defaults below, then
// the override file is applied over that. Unknown keys and impossible values are errors that name
// the key and the file.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace trav_costmap::sim {

/// The procedural heightfield: multi-octave value noise, a tilt and a meandering trail.
struct TerrainConfig {
  double size_x = 60.0;        ///< extent along x [m], centred on the origin
  double size_y = 60.0;        ///< extent along y [m], centred on the origin
  double resolution = 0.1;     ///< heightfield cell [m]
  double amplitude = 0.5;      ///< height amplitude of the first (largest) octave [m]
  double wavelength = 20.0;    ///< wavelength of the first octave [m]
  int octaves = 4;             ///< number of octaves, each half the wavelength of the previous
  double persistence = 0.45;   ///< amplitude ratio between successive octaves
  double tilt_deg = 0.0;       ///< overall slope, rising along +x [deg]
  double trail_width = 2.0;    ///< width of the trail [m]; 0 disables it
  double trail_meander = 6.0;  ///< lateral amplitude of the trail's meander [m]
  double trail_wavelength = 40.0;  ///< wavelength of the meander [m]
  double trail_smoothing = 0.8;    ///< 0..1: how much the trail flattens the noise under it
  double low_grass_fraction = 0.35;  ///< share of the ground textured as low grass, 0..1
};

/// One kind of object placed at random without overlap. Fields a kind does not use are ignored.
struct ObjectKindConfig {
  double density = 0.0;     ///< objects per 100 m²
  double radius_min = 0.1;  ///< [m]
  double radius_max = 0.2;  ///< [m]
  double height_min = 1.0;  ///< trunk / grass height [m]
  double height_max = 2.0;  ///< [m]
  double length_min = 2.0;  ///< fallen-trunk length [m]
  double length_max = 4.0;  ///< [m]
};

struct ObjectsConfig {
  ObjectKindConfig trees{1.0, 0.12, 0.25, 4.0, 8.0, 0, 0};         ///< trunk radius, tree height
  ObjectKindConfig bushes{1.0, 0.4, 0.9, 0.5, 1.2, 0, 0};          ///< radius, height
  ObjectKindConfig rocks{0.5, 0.3, 0.7, 0.3, 0.7, 0, 0};           ///< radius, height
  ObjectKindConfig stones{20.0, 0.03, 0.08, 0.03, 0.08, 0, 0};     ///< radius, height (above ground)
  ObjectKindConfig fallen_trunks{0.2, 0.12, 0.25, 0, 0, 2.0, 5.0}; ///< radius, length
  ObjectKindConfig high_grass{1.5, 0.6, 1.5, 0.5, 0.9, 0, 0};      ///< patch radius, grass height
  double canopy_radius_ratio = 0.35;  ///< canopy radius / tree height
  double canopy_base = 2.2;           ///< lowest canopy height above ground [m]
  double trail_clearance = 0.5;       ///< solid objects keep this far off the trail's edge [m]
  double spawn_clearance = 3.0;       ///< no solid object within this radius of the start [m]
  double route_clearance = 1.2;       ///< solid objects keep this far off the waypoint routes' lines [m]
  double grass_density = 6.0;         ///< camera hit density inside high grass [1/m]
};

/// Dynamics not in the URDF (geometry and masses come from it).
struct VehicleConfig {
  std::string urdf;                    ///< URDF path; empty = the shipped urdf/husky_like.urdf
  double max_speed = 1.0;              ///< [m/s]
  double max_yaw_rate = 2.0;           ///< [rad/s]
  double max_accel = 3.0;              ///< [m/s²]
  double max_yaw_accel = 6.0;          ///< [rad/s²]
  double suspension_stiffness = 12000; ///< per wheel [N/m]
  double suspension_damping = 600;     ///< per wheel [N s/m]
  double suspension_travel = 0.06;     ///< rest-length margin of each wheel's spring [m]
  double friction_long = 0.8;          ///< longitudinal friction coefficient
  double friction_lat = 0.5;           ///< lateral friction coefficient (skid steer slides sideways)
  double slip_stiffness = 1000;        ///< tyre force per slip speed, per wheel [N/(m/s)]
  double motor_force = 110;            ///< maximum drive force per wheel [N]
  double yaw_gain = 2.0;               ///< yaw-rate feedback of the wheel-speed controller [1/s·s]
  double grass_drag = 550;             ///< drag while inside high grass, per speed [N/(m/s)]
  double grass_drag_const = 40;        ///< constant part of the grass drag while moving [N]
};

struct CameraConfig {
  bool enabled = true;
  int width = 640;          ///< [px]
  int height = 480;         ///< [px]
  double hfov_deg = 87.0;   ///< [deg]
  double vfov_deg = 58.0;   ///< [deg]
  double rate = 10.0;       ///< frames per second [Hz]
  double min_range = 0.1;   ///< [m]
  double max_range = 8.0;   ///< [m]
  double noise_subpixel = 0.08;  ///< disparity noise [px]; σ_z = z² · noise_subpixel / (f · baseline)
  double baseline = 0.05;   ///< stereo baseline of the noise model [m]
  int threads = 1;          ///< rendering threads (the frame is identical for any count)
  bool shadows = true;      ///< RGB: cast shadows from the sun (a shadow ray per lit pixel)
};

struct ImuConfig {
  double rate = 200.0;               ///< [Hz]; a multiple of the physics rate divides it
  double accel_noise_density = 4e-3; ///< [m/s²/√Hz]
  double gyro_noise_density = 3e-4;  ///< [rad/s/√Hz]
  double accel_bias_sigma = 0.02;    ///< σ of the constant accelerometer bias drawn per run [m/s²]
  double gyro_bias_sigma = 0.001;    ///< σ of the constant gyro bias drawn per run [rad/s]
};

struct OdometryConfig {
  double rate = 50.0;  ///< [Hz]
};

struct EventConfig {
  double rollover_deg = 45.0;     ///< roll or pitch beyond this is a rollover [deg]
  double stuck_time = 5.0;        ///< no progress for this long while commanded to move [s]
  double stuck_distance = 0.2;    ///< "progress" means moving this far [m]
};

/// A named route: waypoints (world x, y) followed by pure pursuit at a set speed.
struct RouteConfig {
  double speed = 0.8;       ///< [m/s]
  double lookahead = 1.5;   ///< pure-pursuit lookahead [m]
  bool follow_trail = false;  ///< ignore waypoints and drive along the scene's trail
  std::vector<std::pair<double, double>> waypoints;  ///< [m]
};

struct SimConfig {
  std::string preset = "custom";
  std::uint64_t seed = 1;
  TerrainConfig terrain;
  ObjectsConfig objects;
  VehicleConfig vehicle;
  CameraConfig camera;
  ImuConfig imu;
  OdometryConfig odometry;
  EventConfig events;
  double physics_rate = 200.0;  ///< fixed physics step rate [Hz]
  double start_x = 0.0, start_y = 0.0, start_yaw = 0.0;  ///< [m], [rad]
  std::map<std::string, RouteConfig> routes;

  /// @throw std::invalid_argument naming the parameter for impossible values.
  void validate() const;
};

/// The folder holding urdf/ and config/ (compiled in; TRAV_SIM_DATA_DIR in the environment
/// overrides it).
std::string defaultDataDir();

/// Presets found in <data_dir>/config/scenes.
std::vector<std::string> availablePresets(const std::string& data_dir = defaultDataDir());

/// Defaults ← preset YAML ← override YAML (optional, empty = none), validated.
/// @throw std::invalid_argument for an unknown preset, a malformed file, an unknown key or an
///        impossible value, naming the file and the key.
SimConfig loadSimConfig(const std::string& preset, std::uint64_t seed,
                        const std::string& override_file = "",
                        const std::string& data_dir = defaultDataDir());

/// Applies one YAML file over `config` (not validated). @throw std::invalid_argument.
void applyYamlFile(const std::string& path, SimConfig& config);
/// Same, from YAML text; `source` names it in errors.
void applyYamlText(const std::string& text, const std::string& source, SimConfig& config);

}  // namespace trav_costmap::sim
