// URDF → VehicleModel with urdfdom.
#include "trav_costmap/sim/vehicle_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

namespace trav_costmap::sim {
namespace {

Eigen::Isometry3d toIso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

/// Throws std::invalid_argument "`source`: `what`".
[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw std::invalid_argument(source + ": not a valid URDF: " + e.what());
  }
  if (!model) throw std::invalid_argument(source + ": not a valid URDF (urdfdom could not parse it)");
  return model;
}

/// base_link's collision box and mass.
void readChassis(const urdf::ModelInterface& model, const std::string& source, VehicleModel& m) {
  const auto base = model.getLink("base_link");
  if (!base) fail(source, "missing link 'base_link'");
  if (!base->collision || !base->collision->geometry || base->collision->geometry->type != urdf::Geometry::BOX)
    fail(source, "link 'base_link' needs a <collision> with a <box>");
  const auto box = std::static_pointer_cast<urdf::Box>(base->collision->geometry);
  m.chassis_size = Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
  m.chassis_offset = toIso(base->collision->origin).translation();
  if (!base->inertial || !(base->inertial->mass > 0)) fail(source, "link 'base_link' needs an <inertial> with mass > 0");
  m.chassis_mass = base->inertial->mass;
  m.chassis_com_z = base->inertial->origin.position.z;
  if (!(m.chassis_size.minCoeff() > 0)) fail(source, "link 'base_link': box sizes must be > 0");
}

/// Wheel k's cylinder, mass and joint (k: front-left, front-right, rear-left, rear-right); returns
/// its mass [kg].
double readWheel(const urdf::ModelInterface& model, const std::string& source, int k, VehicleModel& m) {
  static const char* const kNames[4] = {"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"};
  const std::string link = kNames[k], joint = link + "_joint";
  const auto l = model.getLink(link);
  if (!l) fail(source, "missing link '" + link + "'");
  if (!l->collision || !l->collision->geometry || l->collision->geometry->type != urdf::Geometry::CYLINDER)
    fail(source, "link '" + link + "' needs a <collision> with a <cylinder>");
  const auto cyl = std::static_pointer_cast<urdf::Cylinder>(l->collision->geometry);
  if (!(cyl->radius > 0 && cyl->length > 0)) fail(source, "link '" + link + "': cylinder radius and length must be > 0");
  if (k == 0) {
    m.wheel_radius = cyl->radius;
    m.wheel_width = cyl->length;
  } else if (std::abs(cyl->radius - m.wheel_radius) > 1e-6) {
    fail(source, "link '" + link + "': all wheels must have the same radius");
  }
  if (!l->inertial || !(l->inertial->mass > 0)) fail(source, "link '" + link + "' needs an <inertial> with mass > 0");
  const auto j = model.getJoint(joint);
  if (!j) fail(source, "missing joint '" + joint + "'");
  if (j->type != urdf::Joint::CONTINUOUS && j->type != urdf::Joint::REVOLUTE)
    fail(source, "joint '" + joint + "' must be continuous");
  if (j->parent_link_name != "base_link" || j->child_link_name != link)
    fail(source, "joint '" + joint + "' must join base_link to " + link);
  m.wheel_pos[k] = toIso(j->parent_to_joint_origin_transform).translation();
  return l->inertial->mass;
}

/// Wheelbase, track and the height of base_link from the wheel positions.
void deriveWheelGeometry(const std::string& source, VehicleModel& m) {
  m.wheelbase = 0.5 * ((m.wheel_pos[0].x() - m.wheel_pos[2].x()) + (m.wheel_pos[1].x() - m.wheel_pos[3].x()));
  m.track = 0.5 * ((m.wheel_pos[0].y() - m.wheel_pos[1].y()) + (m.wheel_pos[2].y() - m.wheel_pos[3].y()));
  if (!(m.wheelbase > 0)) fail(source, "front wheels must be ahead of the rear wheels (wheelbase <= 0)");
  if (!(m.track > 0)) fail(source, "left wheels must be left of the right wheels (track <= 0)");
  m.base_height = m.wheel_radius - m.wheel_pos[0].z();
  if (!(m.base_height > 0)) fail(source, "wheel joints place base_link below the ground");
}

/// camera_joint (required) and imu_joint (optional), both children of base_link.
void readSensorMounts(const urdf::ModelInterface& model, const std::string& source, VehicleModel& m) {
  for (const char* name : {"camera_joint", "imu_joint"}) {
    const auto j = model.getJoint(name);
    if (!j) continue;
    if (j->parent_link_name != "base_link") fail(source, std::string("joint '") + name + "' must have parent base_link");
    (std::string(name) == "camera_joint" ? m.base_from_camera : m.base_from_imu) = toIso(j->parent_to_joint_origin_transform);
  }
  if (!model.getJoint("camera_joint")) fail(source, "missing joint 'camera_joint' (base_link → camera_link)");
}

}  // namespace

VehicleModel parseVehicleModel(const std::string& xml, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = parseUrdf(xml, source);
  VehicleModel m;
  readChassis(*model, source, m);
  double mass_sum = 0;
  for (int k = 0; k < 4; ++k) mass_sum += readWheel(*model, source, k, m);
  m.wheel_mass = mass_sum / 4;
  deriveWheelGeometry(source, m);
  readSensorMounts(*model, source, m);
  return m;
}

VehicleModel loadVehicleModel(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read URDF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseVehicleModel(ss.str(), path);
}

double VehicleModel::comHeight() const {
  double moment = chassis_mass * (base_height + chassis_com_z);
  for (const auto& w : wheel_pos) moment += wheel_mass * (base_height + w.z());
  return moment / totalMass();
}

StabilityGeometry VehicleModel::stability() const { return {0.5 * track, 0.5 * wheelbase, comHeight()}; }

}  // namespace trav_costmap::sim
