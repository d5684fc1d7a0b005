// YAML loading and validation of SimConfig. Each YAML map is read through a KeyReader that records
// which keys were used, so a misspelt key is an error naming it instead of a silently ignored line.
#include "trav_costmap/sim/sim_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#ifndef TRAV_SIM_DATA_DIR
#define TRAV_SIM_DATA_DIR "."
#endif

namespace trav_costmap::sim {
namespace {

class KeyReader {
 public:
  KeyReader(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) fail("", "must be a map");
  }
  template <typename T>
  void get(const std::string& key, T& value) {
    used_.insert(key);
    const YAML::Node v = node_[key];
    if (!v) return;
    try {
      value = v.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "has a value of the wrong type");
    }
  }
  /// Child map, or an undefined node when absent.
  YAML::Node child(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(source_ + ": '" + (key.empty() ? (path_.empty() ? "<root>" : path_) : path(key)) +
                                "' " + what);
  }
  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) fail(k, "is not a known parameter");
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

void readKind(KeyReader& parent, const std::string& key, ObjectKindConfig& k, const std::string& source) {
  const YAML::Node n = parent.child(key);
  if (!n) return;
  KeyReader r(n, parent.path(key), source);
  r.get("density", k.density);
  r.get("radius_min", k.radius_min);
  r.get("radius_max", k.radius_max);
  r.get("height_min", k.height_min);
  r.get("height_max", k.height_max);
  r.get("length_min", k.length_min);
  r.get("length_max", k.length_max);
  r.finish();
}

void readTerrain(KeyReader& t, TerrainConfig& T) {
  t.get("size_x", T.size_x);
  t.get("size_y", T.size_y);
  t.get("resolution", T.resolution);
  t.get("amplitude", T.amplitude);
  t.get("wavelength", T.wavelength);
  t.get("octaves", T.octaves);
  t.get("persistence", T.persistence);
  t.get("tilt_deg", T.tilt_deg);
  t.get("trail_width", T.trail_width);
  t.get("trail_meander", T.trail_meander);
  t.get("trail_wavelength", T.trail_wavelength);
  t.get("trail_smoothing", T.trail_smoothing);
  t.get("low_grass_fraction", T.low_grass_fraction);
}

void readObjects(KeyReader& o, ObjectsConfig& O, const std::string& source) {
  readKind(o, "trees", O.trees, source);
  readKind(o, "bushes", O.bushes, source);
  readKind(o, "rocks", O.rocks, source);
  readKind(o, "stones", O.stones, source);
  readKind(o, "fallen_trunks", O.fallen_trunks, source);
  readKind(o, "high_grass", O.high_grass, source);
  o.get("canopy_radius_ratio", O.canopy_radius_ratio);
  o.get("canopy_base", O.canopy_base);
  o.get("trail_clearance", O.trail_clearance);
  o.get("spawn_clearance", O.spawn_clearance);
  o.get("route_clearance", O.route_clearance);
  o.get("grass_density", O.grass_density);
}

void readVehicle(KeyReader& v, VehicleConfig& V) {
  v.get("urdf", V.urdf);
  v.get("max_speed", V.max_speed);
  v.get("max_yaw_rate", V.max_yaw_rate);
  v.get("max_accel", V.max_accel);
  v.get("max_yaw_accel", V.max_yaw_accel);
  v.get("suspension_stiffness", V.suspension_stiffness);
  v.get("suspension_damping", V.suspension_damping);
  v.get("suspension_travel", V.suspension_travel);
  v.get("friction_long", V.friction_long);
  v.get("friction_lat", V.friction_lat);
  v.get("slip_stiffness", V.slip_stiffness);
  v.get("motor_force", V.motor_force);
  v.get("yaw_gain", V.yaw_gain);
  v.get("grass_drag", V.grass_drag);
  v.get("grass_drag_const", V.grass_drag_const);
}

void readCamera(KeyReader& v, CameraConfig& C) {
  v.get("enabled", C.enabled);
  v.get("width", C.width);
  v.get("height", C.height);
  v.get("hfov_deg", C.hfov_deg);
  v.get("vfov_deg", C.vfov_deg);
  v.get("rate", C.rate);
  v.get("min_range", C.min_range);
  v.get("max_range", C.max_range);
  v.get("noise_subpixel", C.noise_subpixel);
  v.get("baseline", C.baseline);
  v.get("threads", C.threads);
  v.get("shadows", C.shadows);
}

void readImu(KeyReader& v, ImuConfig& imu) {
  v.get("rate", imu.rate);
  v.get("accel_noise_density", imu.accel_noise_density);
  v.get("gyro_noise_density", imu.gyro_noise_density);
  v.get("accel_bias_sigma", imu.accel_bias_sigma);
  v.get("gyro_bias_sigma", imu.gyro_bias_sigma);
}

void readEvents(KeyReader& v, EventConfig& events) {
  v.get("rollover_deg", events.rollover_deg);
  v.get("stuck_time", events.stuck_time);
  v.get("stuck_distance", events.stuck_distance);
}

// The map `key` of `parent`, when present, read by `read(reader)`; every key it holds must be read.
template <typename Read>
void readSection(KeyReader& parent, const std::string& key, const std::string& source, Read&& read) {
  const YAML::Node n = parent.child(key);
  if (!n) return;
  KeyReader r(n, parent.path(key), source);
  read(r);
  r.finish();
}

void readWaypoints(KeyReader& v, RouteConfig& route) {
  const YAML::Node w = v.child("waypoints");
  if (!w) return;
  if (!w.IsSequence()) v.fail("waypoints", "must be a list of [x, y] pairs");
  route.waypoints.clear();
  for (const auto& p : w) {
    if (!p.IsSequence() || p.size() != 2) v.fail("waypoints", "must be a list of [x, y] pairs");
    try {
      route.waypoints.emplace_back(p[0].as<double>(), p[1].as<double>());
    } catch (const YAML::Exception&) {
      v.fail("waypoints", "holds a non-numeric coordinate");
    }
  }
}

// `routes:` maps names to routes; a route named again changes the earlier one's keys it names.
void readRoutes(KeyReader& r, std::map<std::string, RouteConfig>& routes, const std::string& source) {
  const YAML::Node n = r.child("routes");
  if (!n) return;
  if (!n.IsMap()) r.fail("routes", "must be a map of route names");
  for (const auto& kv : n) {
    const std::string name = kv.first.as<std::string>();
    KeyReader v(kv.second, "routes." + name, source);
    RouteConfig route = routes.count(name) ? routes[name] : RouteConfig{};
    v.get("speed", route.speed);
    v.get("lookahead", route.lookahead);
    v.get("follow_trail", route.follow_trail);
    readWaypoints(v, route);
    v.finish();
    routes[name] = route;
  }
}

void applyNode(const YAML::Node& root, const std::string& source, SimConfig& c) {
  if (!root || root.IsNull()) return;
  KeyReader r(root, "", source);
  r.get("preset", c.preset);
  r.get("physics_rate", c.physics_rate);
  r.get("start_x", c.start_x);
  r.get("start_y", c.start_y);
  r.get("start_yaw", c.start_yaw);
  readSection(r, "terrain", source, [&](KeyReader& t) { readTerrain(t, c.terrain); });
  readSection(r, "objects", source, [&](KeyReader& o) { readObjects(o, c.objects, source); });
  readSection(r, "vehicle", source, [&](KeyReader& v) { readVehicle(v, c.vehicle); });
  readSection(r, "camera", source, [&](KeyReader& v) { readCamera(v, c.camera); });
  readSection(r, "imu", source, [&](KeyReader& v) { readImu(v, c.imu); });
  readSection(r, "odometry", source, [&](KeyReader& v) { v.get("rate", c.odometry.rate); });
  readSection(r, "events", source, [&](KeyReader& v) { readEvents(v, c.events); });
  readRoutes(r, c.routes, source);
  r.finish();
}

void require(bool ok, const std::string& name, const std::string& what) {
  if (!ok) throw std::invalid_argument("sim config: " + name + " " + what);
}
bool fin(double v) { return std::isfinite(v); }

void checkKind(const ObjectKindConfig& k, const std::string& name, bool uses_height, bool uses_length) {
  require(fin(k.density) && k.density >= 0, "objects." + name + ".density", "must be >= 0");
  require(fin(k.radius_min) && k.radius_min > 0, "objects." + name + ".radius_min", "must be > 0");
  require(fin(k.radius_max) && k.radius_max >= k.radius_min, "objects." + name + ".radius_max",
          "must be >= radius_min");
  if (uses_height) {
    require(fin(k.height_min) && k.height_min > 0, "objects." + name + ".height_min", "must be > 0");
    require(fin(k.height_max) && k.height_max >= k.height_min, "objects." + name + ".height_max",
            "must be >= height_min");
  }
  if (uses_length) {
    require(fin(k.length_min) && k.length_min > 0, "objects." + name + ".length_min", "must be > 0");
    require(fin(k.length_max) && k.length_max >= k.length_min, "objects." + name + ".length_max",
            "must be >= length_min");
  }
}


void validateTerrain(const TerrainConfig& T) {
  require(fin(T.size_x) && T.size_x > 1, "terrain.size_x", "must be > 1 m");
  require(fin(T.size_y) && T.size_y > 1, "terrain.size_y", "must be > 1 m");
  require(fin(T.resolution) && T.resolution >= 0.01 && T.resolution <= 1.0, "terrain.resolution",
          "must be in [0.01, 1] m");
  require(T.size_x / T.resolution <= 4096 && T.size_y / T.resolution <= 4096, "terrain.size_x/size_y",
          "give more than 4096 cells per side at this resolution");
  require(fin(T.amplitude) && T.amplitude >= 0, "terrain.amplitude", "must be >= 0");
  require(fin(T.wavelength) && T.wavelength > 0, "terrain.wavelength", "must be > 0");
  require(T.octaves >= 1 && T.octaves <= 12, "terrain.octaves", "must be in [1, 12]");
  require(fin(T.persistence) && T.persistence >= 0 && T.persistence <= 1, "terrain.persistence",
          "must be in [0, 1]");
  require(fin(T.tilt_deg) && std::abs(T.tilt_deg) < 80, "terrain.tilt_deg", "must be in (-80, 80) deg");
  require(fin(T.trail_width) && T.trail_width >= 0, "terrain.trail_width", "must be >= 0");
  require(fin(T.trail_meander) && T.trail_meander >= 0, "terrain.trail_meander", "must be >= 0");
  require(fin(T.trail_wavelength) && T.trail_wavelength > 0, "terrain.trail_wavelength", "must be > 0");
  require(fin(T.trail_smoothing) && T.trail_smoothing >= 0 && T.trail_smoothing <= 1,
          "terrain.trail_smoothing", "must be in [0, 1]");
  require(fin(T.low_grass_fraction) && T.low_grass_fraction >= 0 && T.low_grass_fraction <= 1,
          "terrain.low_grass_fraction", "must be in [0, 1]");
}

void validateObjects(const ObjectsConfig& O) {
  checkKind(O.trees, "trees", true, false);
  checkKind(O.bushes, "bushes", true, false);
  checkKind(O.rocks, "rocks", true, false);
  checkKind(O.stones, "stones", true, false);
  checkKind(O.fallen_trunks, "fallen_trunks", false, true);
  checkKind(O.high_grass, "high_grass", true, false);
  require(fin(O.canopy_radius_ratio) && O.canopy_radius_ratio >= 0, "objects.canopy_radius_ratio", "must be >= 0");
  require(fin(O.canopy_base) && O.canopy_base >= 0, "objects.canopy_base", "must be >= 0");
  require(fin(O.trail_clearance) && O.trail_clearance >= 0, "objects.trail_clearance", "must be >= 0");
  require(fin(O.spawn_clearance) && O.spawn_clearance >= 0, "objects.spawn_clearance", "must be >= 0");
  require(fin(O.route_clearance) && O.route_clearance >= 0, "objects.route_clearance", "must be >= 0");
  require(fin(O.grass_density) && O.grass_density > 0, "objects.grass_density", "must be > 0");
}

void validateVehicle(const VehicleConfig& V) {
  for (auto [v, n] : {std::pair{V.max_speed, "max_speed"}, {V.max_yaw_rate, "max_yaw_rate"},
                      {V.max_accel, "max_accel"}, {V.max_yaw_accel, "max_yaw_accel"},
                      {V.suspension_stiffness, "suspension_stiffness"}, {V.suspension_travel, "suspension_travel"},
                      {V.friction_long, "friction_long"}, {V.friction_lat, "friction_lat"},
                      {V.slip_stiffness, "slip_stiffness"}, {V.motor_force, "motor_force"}})
    require(fin(v) && v > 0, std::string("vehicle.") + n, "must be > 0");
  for (auto [v, n] : {std::pair{V.suspension_damping, "suspension_damping"}, {V.yaw_gain, "yaw_gain"},
                      {V.grass_drag, "grass_drag"}, {V.grass_drag_const, "grass_drag_const"}})
    require(fin(v) && v >= 0, std::string("vehicle.") + n, "must be >= 0");
}

void validateCamera(const CameraConfig& C, double physics_rate) {
  require(C.width >= 1 && C.width <= 4096, "camera.width", "must be in [1, 4096] px (a camera needs rays)");
  require(C.height >= 1 && C.height <= 4096, "camera.height", "must be in [1, 4096] px (a camera needs rays)");
  require(fin(C.hfov_deg) && C.hfov_deg > 1 && C.hfov_deg < 170, "camera.hfov_deg", "must be in (1, 170) deg");
  require(fin(C.vfov_deg) && C.vfov_deg > 1 && C.vfov_deg < 170, "camera.vfov_deg", "must be in (1, 170) deg");
  require(fin(C.rate) && C.rate > 0 && C.rate <= physics_rate, "camera.rate", "must be in (0, physics_rate] Hz");
  require(fin(C.min_range) && C.min_range >= 0, "camera.min_range", "must be >= 0");
  require(fin(C.max_range) && C.max_range > C.min_range, "camera.max_range", "must be > min_range");
  require(fin(C.noise_subpixel) && C.noise_subpixel >= 0, "camera.noise_subpixel", "must be >= 0");
  require(fin(C.baseline) && C.baseline > 0, "camera.baseline", "must be > 0");
  require(C.threads >= 1 && C.threads <= 256, "camera.threads", "must be in [1, 256]");
}

void validateRatesAndEvents(const SimConfig& c) {
  require(fin(c.physics_rate) && c.physics_rate >= 50 && c.physics_rate <= 5000, "physics_rate",
          "must be in [50, 5000] Hz");
  require(fin(c.imu.rate) && c.imu.rate > 0 && c.imu.rate <= c.physics_rate, "imu.rate",
          "must be in (0, physics_rate] Hz");
  require(fin(c.imu.accel_noise_density) && c.imu.accel_noise_density >= 0, "imu.accel_noise_density", "must be >= 0");
  require(fin(c.imu.gyro_noise_density) && c.imu.gyro_noise_density >= 0, "imu.gyro_noise_density", "must be >= 0");
  require(fin(c.imu.accel_bias_sigma) && c.imu.accel_bias_sigma >= 0, "imu.accel_bias_sigma", "must be >= 0");
  require(fin(c.imu.gyro_bias_sigma) && c.imu.gyro_bias_sigma >= 0, "imu.gyro_bias_sigma", "must be >= 0");
  require(fin(c.odometry.rate) && c.odometry.rate > 0 && c.odometry.rate <= c.physics_rate, "odometry.rate",
          "must be in (0, physics_rate] Hz");
  require(fin(c.events.rollover_deg) && c.events.rollover_deg > 0 && c.events.rollover_deg <= 180,
          "events.rollover_deg", "must be in (0, 180] deg");
  require(fin(c.events.stuck_time) && c.events.stuck_time > 0, "events.stuck_time", "must be > 0");
  require(fin(c.events.stuck_distance) && c.events.stuck_distance > 0, "events.stuck_distance", "must be > 0");
}

void validateRoutes(const std::map<std::string, RouteConfig>& routes, double trail_width) {
  for (const auto& [name, r] : routes) {
    require(fin(r.speed) && r.speed > 0, "routes." + name + ".speed", "must be > 0");
    require(fin(r.lookahead) && r.lookahead > 0, "routes." + name + ".lookahead", "must be > 0");
    require(r.follow_trail || !r.waypoints.empty(), "routes." + name, "needs waypoints or follow_trail: true");
    if (r.follow_trail) require(trail_width > 0, "routes." + name + ".follow_trail", "needs a trail (terrain.trail_width > 0)");
  }
}

}  // namespace

void SimConfig::validate() const {
  validateTerrain(terrain);
  validateObjects(objects);
  validateVehicle(vehicle);
  validateCamera(camera, physics_rate);
  validateRatesAndEvents(*this);
  require(fin(start_x) && fin(start_y) && fin(start_yaw), "start_x/start_y/start_yaw", "must be finite");
  validateRoutes(routes, terrain.trail_width);
}

std::string defaultDataDir() {
  if (const char* env = std::getenv("TRAV_SIM_DATA_DIR"); env && *env) return env;
  return TRAV_SIM_DATA_DIR;
}

std::vector<std::string> availablePresets(const std::string& data_dir) {
  std::vector<std::string> out;
  const std::filesystem::path dir = std::filesystem::path(data_dir) / "config" / "scenes";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

void applyYamlText(const std::string& text, const std::string& source, SimConfig& config) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": malformed YAML: " + e.what());
  }
  applyNode(root, source, config);
}

void applyYamlFile(const std::string& path, SimConfig& config) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read YAML file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  applyYamlText(ss.str(), path, config);
}

SimConfig loadSimConfig(const std::string& preset, std::uint64_t seed, const std::string& override_file,
                        const std::string& data_dir) {
  SimConfig c;
  const auto presets = availablePresets(data_dir);
  if (std::find(presets.begin(), presets.end(), preset) == presets.end()) {
    std::string list;
    for (const auto& p : presets) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument("unknown scene preset '" + preset + "' (available: " +
                                (list.empty() ? "none found in " + data_dir + "/config/scenes" : list) + ")");
  }
  applyYamlFile((std::filesystem::path(data_dir) / "config" / "scenes" / (preset + ".yaml")).string(), c);
  c.preset = preset;
  c.seed = seed;
  if (!override_file.empty()) applyYamlFile(override_file, c);
  if (c.vehicle.urdf.empty()) c.vehicle.urdf = (std::filesystem::path(data_dir) / "urdf" / "husky_like.urdf").string();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (preset '" + preset + "'" +
                                (override_file.empty() ? "" : ", override '" + override_file + "'") + ")");
  }
  return c;
}

}  // namespace trav_costmap::sim
