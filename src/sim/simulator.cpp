// Bullet world, vehicle dynamics, sensors and events (see simulator.hpp).
//
// The vehicle is not btRaycastVehicle: its friction model resists the sideways sliding a skid-steer
// vehicle needs to turn in place, so commanded yaw rates are not reached. Instead each wheel is a
// Bullet ray test (hits the heightfield and every static body) with a spring-damper suspension and
// a tyre force from the slip between the wheel's commanded surface speed and the ground, limited by
// anisotropic friction (longitudinal μ > lateral μ, as skid-steer tyres behave) and the motor force.
#include "trav_costmap/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include "random.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

std::string SimEvent::describe() const {
  std::ostringstream s;
  s << "t=" << double(stamp_ns) * 1e-9 << " s ";
  switch (type) {
    case EventType::kCollision:
      s << "collision with " << semanticClass(label).name << " (object " << object << ")";
      break;
    case EventType::kRollover: s << "rollover"; break;
    case EventType::kStuck: s << "stuck"; break;
    case EventType::kLeftMap: s << "left the map"; break;
  }
  return s.str();
}

namespace {

constexpr double kGravity = 9.81;
constexpr int kTerrainIndex = -1;

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

class WheelRay : public btCollisionWorld::ClosestRayResultCallback {
 public:
  WheelRay(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self_(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (static_cast<const btCollisionObject*>(proxy->m_clientObject) == self_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }

 private:
  const btCollisionObject* self_;
};

}  // namespace

struct Simulator::Impl {
  SimConfig config;
  World world;
  VehicleModel model;
  RayCaster caster;
  RgbdCamera camera;
  SensorSink* sink = nullptr;

  // Bullet (declaration order is destruction order reversed: the world goes before its parts).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> dyn;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::unique_ptr<btCompoundShape> chassis_shape;
  std::unique_ptr<btBoxShape> chassis_box;
  std::unique_ptr<btRigidBody> chassis;

  // Clock and rates.
  std::int64_t step_ns = 5'000'000, now_ns = 0;
  std::uint64_t steps = 0;
  int imu_every = 1, odom_every = 4, camera_every = 20;
  double dt = 0.005;

  // Controller.
  double v_cmd = 0, w_cmd = 0, v_ref = 0, w_ref = 0, yaw_integral = 0;
  double spring_rest = 0;  // spring length at zero force [m]
  std::array<double, 4> spring_len{}, spring_len_prev{};
  std::array<bool, 4> contact{};
  bool in_grass = false;

  // Sensors.
  detail::Rng imu_rng{0};
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero(), gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_prev_imu = Eigen::Vector3d::Zero(), w_prev_imu = Eigen::Vector3d::Zero();
  std::uint64_t camera_index = 0;
  CameraFrame frame;

  // Events.
  std::vector<SimEvent> events;
  std::vector<std::int32_t> touching;  // objects in contact with the chassis at the last step
  bool rolled_over = false, left_map = false;
  Eigen::Vector2d stuck_anchor = Eigen::Vector2d::Zero();
  std::int64_t stuck_anchor_ns = 0;
  bool stuck_reported = false;

  Impl(const SimConfig& c, World w)
      : config(c),
        world(std::move(w)),
        model(loadVehicleModel(c.vehicle.urdf)),
        caster(world),
        camera(c.camera, model.base_from_camera, detail::hash3(c.seed, 0xca, 0)) {
    config.validate();
    step_ns = std::int64_t(std::llround(1e9 / config.physics_rate));
    dt = double(step_ns) * 1e-9;
    imu_every = std::max(1, int(std::lround(config.physics_rate / config.imu.rate)));
    odom_every = std::max(1, int(std::lround(config.physics_rate / config.odometry.rate)));
    camera_every = std::max(1, int(std::lround(config.physics_rate / config.camera.rate)));
    const double static_load = model.totalMass() * kGravity / 4;
    spring_rest = config.vehicle.suspension_travel + static_load / config.vehicle.suspension_stiffness;
    imu_rng = detail::Rng(detail::hash3(config.seed, 0x1e0, 0));
    accel_bias = Eigen::Vector3d(imu_rng.normal(), imu_rng.normal(), imu_rng.normal()) * config.imu.accel_bias_sigma;
    gyro_bias = Eigen::Vector3d(imu_rng.normal(), imu_rng.normal(), imu_rng.normal()) * config.imu.gyro_bias_sigma;
    buildPhysics();
    place(config.start_x, config.start_y, config.start_yaw);
  }

  ~Impl() {
    if (dyn) {
      if (chassis) dyn->removeRigidBody(chassis.get());
      for (auto& b : statics) dyn->removeRigidBody(b.get());
    }
  }

  void addStatic(btCollisionShape* shape, const btTransform& tr, int label, int index) {
    auto ms = std::make_unique<btDefaultMotionState>(tr);
    btRigidBody::btRigidBodyConstructionInfo info(0, ms.get(), shape, btVector3(0, 0, 0));
    info.m_friction = 0.8f;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(label);
    body->setUserIndex2(index);
    // Static bodies asleep: Bullet then never pairs them with each other.
    body->setActivationState(ISLAND_SLEEPING);
    dyn->addRigidBody(body.get());
    motion_states.push_back(std::move(ms));
    statics.push_back(std::move(body));
  }

  void buildPhysics() {
    collision_config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    dyn = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                     collision_config.get());
    dyn->setGravity(btVector3(0, 0, btScalar(-kGravity)));
    addTerrain();
    addObjects();
    addChassis();
  }

  /// The terrain as a static heightfield.
  void addTerrain() {
    const Terrain& T = world.terrain();
    auto hf = std::make_unique<btHeightfieldTerrainShape>(T.nx(), T.ny(), T.heights().data(), T.minHeight(),
                                                          T.maxHeight(), 2, false);
    hf->setLocalScaling(btVector3(btScalar(T.resolution()), btScalar(T.resolution()), 1));
    hf->buildAccelerator();
    btTransform tr;
    tr.setIdentity();
    // Bullet centres the heightfield on its bounds.
    tr.setOrigin(btVector3(btScalar(0.5 * (T.x0() + T.xMax())), btScalar(0.5 * (T.y0() + T.yMax())),
                           btScalar(0.5 * (T.minHeight() + T.maxHeight()))));
    addStatic(hf.get(), tr, semantic::kGround, kTerrainIndex);
    shapes.push_back(std::move(hf));
  }

  /// Bullet's shape of a solid object, placed by `t` (nullptr for grass, which has no body).
  static std::unique_ptr<btCollisionShape> objectShape(const SceneObject& o, btTransform& t) {
    t.setIdentity();
    t.setOrigin(bt(o.center.cast<double>()));
    switch (o.shape) {
      case ShapeType::kCylinder:
        return std::make_unique<btCylinderShapeZ>(btVector3(o.size.x(), o.size.x(), o.size.z()));
      case ShapeType::kEllipsoid: {
        const btVector3 zero(0, 0, 0);
        const btScalar one = 1;
        auto s = std::make_unique<btMultiSphereShape>(&zero, &one, 1);
        s->setLocalScaling(btVector3(o.size.x(), o.size.y(), o.size.z()));
        return s;
      }
      case ShapeType::kCapsule:
        t.setRotation(btQuaternion(btVector3(0, 0, 1), o.yaw));
        return std::make_unique<btCapsuleShapeX>(o.size.x(), 2 * o.size.y());
      case ShapeType::kBox:
        t.setRotation(btQuaternion(btVector3(0, 0, 1), o.yaw));
        return std::make_unique<btBoxShape>(btVector3(o.size.x(), o.size.y(), o.size.z()));
      case ShapeType::kGrass: return nullptr;
    }
    return nullptr;
  }

  /// Every solid object as a static body (its index in World::objects() as user index 2).
  void addObjects() {
    const auto& objs = world.objects();
    for (std::size_t k = 0; k < objs.size(); ++k) {
      if (!objs[k].solid) continue;
      btTransform t;
      std::unique_ptr<btCollisionShape> shape = objectShape(objs[k], t);
      if (!shape) continue;
      addStatic(shape.get(), t, objs[k].label, int(k));
      shapes.push_back(std::move(shape));
    }
  }

  /// Chassis: the URDF's box, offset in base_link; the body's frame is base_link.
  void addChassis() {
    chassis_box = std::make_unique<btBoxShape>(bt(model.chassis_size * 0.5));
    chassis_shape = std::make_unique<btCompoundShape>();
    btTransform off;
    off.setIdentity();
    off.setOrigin(bt(model.chassis_offset));
    chassis_shape->addChildShape(off, chassis_box.get());
    const btScalar mass = btScalar(model.totalMass());
    btVector3 inertia;
    chassis_box->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, chassis_shape.get(), inertia);
    info.m_friction = 0.5f;
    chassis = std::make_unique<btRigidBody>(info);
    chassis->setActivationState(DISABLE_DEACTIVATION);
    chassis->setUserIndex(-1);
    dyn->addRigidBody(chassis.get());
  }

  void place(double x, double y, double yaw) {
    // Aligned with the ground under the wheels: a level chassis on a slope would sit in the hill.
    const Terrain& T = world.terrain();
    const Eigen::Rotation2Dd rot(yaw);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    double ground = 0;
    for (const auto& w : model.wheel_pos) {
      const Eigen::Vector2d p = Eigen::Vector2d(x, y) + rot * w.head<2>();
      n += T.normal(float(p.x()), float(p.y())).cast<double>();
      ground += 0.25 * T.height(float(p.x()), float(p.y()));
    }
    n.normalize();
    Eigen::Vector3d fwd(std::cos(yaw), std::sin(yaw), 0);
    fwd = (fwd - n * n.dot(fwd)).normalized();
    Eigen::Matrix3d R;
    R.col(0) = fwd;
    R.col(1) = n.cross(fwd);
    R.col(2) = n;
    const Eigen::Vector3d origin = Eigen::Vector3d(x, y, ground) + n * (model.base_height + 0.002);
    const Eigen::Quaterniond q(R);
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(bt(origin));
    tr.setRotation(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())));
    chassis->setWorldTransform(tr);
    chassis->setLinearVelocity(btVector3(0, 0, 0));
    chassis->setAngularVelocity(btVector3(0, 0, 0));
    chassis->clearForces();
    v_prev_imu.setZero();
    w_prev_imu.setZero();
    v_ref = w_ref = yaw_integral = 0;
    for (int k = 0; k < 4; ++k) spring_len[k] = spring_len_prev[k] = spring_rest;
    stuck_anchor = Eigen::Vector2d(x, y);
    stuck_anchor_ns = now_ns;
    stuck_reported = false;
    left_map = false;
  }

  Eigen::Isometry3d pose() const {
    const btTransform& t = chassis->getWorldTransform();
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    const btQuaternion q = t.getRotation();
    p.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
    p.translation() = eig(t.getOrigin());
    return p;
  }

  /// The chassis's pose and velocities at the start of a physics step.
  struct ChassisMotion {
    Eigen::Isometry3d pose;
    Eigen::Vector3d up, fwd;  ///< chassis z and x axes in the world
    Eigen::Vector3d v, w;     ///< linear and angular velocity in the world
    Eigen::Vector3d com;      ///< the body's origin (base_link) in the world
  };

  void applyVehicleForces() {
    const Eigen::Isometry3d P = pose();
    const Eigen::Matrix3d R = P.linear();
    const ChassisMotion m{P, R.col(2), R.col(0), eig(chassis->getLinearVelocity()), eig(chassis->getAngularVelocity()),
                          P.translation()};
    const auto [left, right] = wheelSurfaceSpeeds(R, m.w);
    for (int k = 0; k < 4; ++k) {
      const bool is_left = (k == 0 || k == 2);
      applyWheelForce(k, m, std::clamp(is_left ? left : right, -2.5, 2.5));
    }
    applyGrassDrag(m);
  }

  /// Wheel-speed controller: rate-limited references, yaw-rate PI on the measured yaw rate. Returns
  /// the left and right wheels' commanded surface speeds [m/s].
  std::pair<double, double> wheelSurfaceSpeeds(const Eigen::Matrix3d& R, const Eigen::Vector3d& w) {
    const VehicleConfig& vc = config.vehicle;
    const double dv = std::clamp(v_cmd - v_ref, -vc.max_accel * dt, vc.max_accel * dt);
    v_ref += dv;
    const double dw = std::clamp(w_cmd - w_ref, -vc.max_yaw_accel * dt, vc.max_yaw_accel * dt);
    w_ref += dw;
    const double yaw_rate = (R.transpose() * w).z();
    const double err = w_ref - yaw_rate;
    yaw_integral = std::clamp(yaw_integral + err * dt, -2.0, 2.0);
    const double w_wheels = w_ref + vc.yaw_gain * (0.5 * err + yaw_integral);
    const double half_track = 0.5 * model.track;
    return {v_ref - w_wheels * half_track, v_ref + w_wheels * half_track};
  }

  /// Wheel k's suspension ray and spring: its normal load [N] and the ground contact (point and
  /// normal), or nothing when the wheel hangs free (the spring is then at rest).
  std::optional<double> wheelLoad(int k, const ChassisMotion& m, Eigen::Vector3d& p, Eigen::Vector3d& n) {
    const VehicleConfig& vc = config.vehicle;
    const Eigen::Vector3d hard = m.pose * (model.wheel_pos[k] + Eigen::Vector3d(0, 0, vc.suspension_travel));
    const double ray_len = spring_rest + model.wheel_radius;
    const Eigen::Vector3d to = hard - m.up * ray_len;
    WheelRay cb(bt(hard), bt(to), chassis.get());
    dyn->rayTest(bt(hard), bt(to), cb);
    contact[k] = cb.hasHit();
    if (!contact[k]) {
      spring_len_prev[k] = spring_len[k] = spring_rest;
      return std::nullopt;
    }
    const double dist = double(cb.m_closestHitFraction) * ray_len;
    spring_len[k] = std::max(0.0, dist - model.wheel_radius);
    const double rate = (spring_len[k] - spring_len_prev[k]) / dt;
    spring_len_prev[k] = spring_len[k];
    const double load = vc.suspension_stiffness * (spring_rest - spring_len[k]) - vc.suspension_damping * rate;
    p = eig(cb.m_hitPointWorld);
    n = eig(cb.m_hitNormalWorld);
    if (n.norm() < 1e-6) n = m.up;
    n.normalize();
    if (n.dot(m.up) < 0.2) n = m.up;  // a near-vertical face is a collision, not a tyre contact
    return std::max(0.0, load);
  }

  /// Suspension and tyre force of wheel k, driven at `surface_speed` [m/s].
  void applyWheelForce(int k, const ChassisMotion& m, double surface_speed) {
    const VehicleConfig& vc = config.vehicle;
    Eigen::Vector3d p, n;
    const std::optional<double> wheel_load = wheelLoad(k, m, p, n);
    if (!wheel_load) return;
    const double load = *wheel_load;
    Eigen::Vector3d f_dir = m.fwd - n * n.dot(m.fwd);
    if (f_dir.norm() < 1e-6) return;
    f_dir.normalize();
    const Eigen::Vector3d l_dir = n.cross(f_dir);
    const Eigen::Vector3d vp = m.v + m.w.cross(p - m.com);
    const double slip = surface_speed - vp.dot(f_dir);
    const double limit_long = std::min(vc.friction_long * load, vc.motor_force);
    const double limit_lat = vc.friction_lat * load;
    double fl = vc.slip_stiffness * slip, ft = -vc.slip_stiffness * vp.dot(l_dir);
    fl = std::clamp(fl, -limit_long, limit_long);
    ft = std::clamp(ft, -limit_lat, limit_lat);
    // Friction ellipse: longitudinal and lateral grip share the same contact.
    const double el = (limit_long > 0 ? fl / (vc.friction_long * load + 1e-9) : 0);
    const double et = (limit_lat > 0 ? ft / (limit_lat + 1e-9) : 0);
    const double e = std::sqrt(el * el + et * et);
    if (e > 1) {
      fl /= e;
      ft /= e;
    }
    const Eigen::Vector3d force = m.up * load + f_dir * fl + l_dir * ft;
    chassis->applyForce(bt(force), bt(p - m.com));
  }

  /// High grass: drag against the horizontal motion, in proportion to how much of the chassis'
  /// footprint (centre and four corners) overlaps grass.
  void applyGrassDrag(const ChassisMotion& m) {
    const VehicleConfig& vc = config.vehicle;
    int inside = world.inHighGrass(m.com.x(), m.com.y()) ? 1 : 0;
    for (int cx : {-1, 1})
      for (int cy : {-1, 1}) {
        const Eigen::Vector3d corner =
            m.pose * Eigen::Vector3d(cx * 0.5 * model.chassis_size.x(), cy * 0.5 * model.chassis_size.y(), 0);
        inside += world.inHighGrass(corner.x(), corner.y()) ? 1 : 0;
      }
    in_grass = inside > 0;
    if (!in_grass) return;
    Eigen::Vector3d vh(m.v.x(), m.v.y(), 0);
    const double speed = vh.norm();
    if (speed > 1e-3) {
      const double drag = (inside / 5.0) * (vc.grass_drag * speed + vc.grass_drag_const * std::min(1.0, speed / 0.05));
      chassis->applyCentralForce(bt(-vh / speed * drag));
    }
  }

  void emit(const SimEvent& e) {
    events.push_back(e);
    if (sink) sink->onEvent(e);
  }

  void checkEvents(const Eigen::Isometry3d& P) {
    // Collisions: new contacts of the chassis with solid obstacles.
    std::vector<std::int32_t> now;
    const int nm = dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const btCollisionObject* other = a == chassis.get() ? b : (b == chassis.get() ? a : nullptr);
      if (!other) continue;
      bool touching_now = false;
      for (int c = 0; c < man->getNumContacts(); ++c)
        if (man->getContactPoint(c).getDistance() < 0.005f) touching_now = true;
      if (!touching_now) continue;
      const int label = other->getUserIndex(), index = other->getUserIndex2();
      if (index < 0 || !isImpassable(std::uint32_t(label))) continue;
      now.push_back(index);
      if (std::find(touching.begin(), touching.end(), index) == touching.end()) {
        SimEvent e;
        e.stamp_ns = now_ns;
        e.type = EventType::kCollision;
        e.label = std::uint8_t(label);
        e.object = index;
        emit(e);
      }
    }
    touching = std::move(now);

    const Eigen::Matrix3d R = P.linear();
    const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double lim = config.events.rollover_deg * M_PI / 180.0;
    const bool over = std::abs(roll) > lim || std::abs(pitch) > lim;
    if (over && !rolled_over) {
      SimEvent e;
      e.stamp_ns = now_ns;
      e.type = EventType::kRollover;
      emit(e);
    }
    rolled_over = over;

    const Eigen::Vector2d xy = P.translation().head<2>();
    if (!left_map && !world.terrain().inside(xy.x(), xy.y())) {
      left_map = true;
      SimEvent e;
      e.stamp_ns = now_ns;
      e.type = EventType::kLeftMap;
      emit(e);
    }
    if ((xy - stuck_anchor).norm() > config.events.stuck_distance || std::abs(v_cmd) < 0.05) {
      stuck_anchor = xy;
      stuck_anchor_ns = now_ns;
      stuck_reported = false;
    } else if (!stuck_reported && double(now_ns - stuck_anchor_ns) * 1e-9 > config.events.stuck_time) {
      SimEvent e;
      e.stamp_ns = now_ns;
      e.type = EventType::kStuck;
      emit(e);
      stuck_reported = true;
    }
  }

  void step() {
    applyVehicleForces();
    dyn->stepSimulation(btScalar(dt), 1, btScalar(dt));
    ++steps;
    now_ns += step_ns;
    const Eigen::Isometry3d P = pose();
    checkEvents(P);
    const Eigen::Matrix3d R = P.linear();
    const Eigen::Vector3d v = eig(chassis->getLinearVelocity()), w = eig(chassis->getAngularVelocity());
    if (steps % std::uint64_t(imu_every) == 0) {
      const double T = dt * imu_every;
      const Eigen::Vector3d alpha = (w - w_prev_imu) / T;
      // Acceleration at the IMU's mount point (imu_joint), not at base_link: a + α×r + ω×(ω×r).
      const Eigen::Vector3d r = R * model.base_from_imu.translation();
      const Eigen::Vector3d a = (v - v_prev_imu) / T + alpha.cross(r) + w.cross(w.cross(r));
      const Eigen::Matrix3d R_imu = R * model.base_from_imu.linear();
      v_prev_imu = v;
      w_prev_imu = w;
      ImuSample s;
      s.stamp_ns = now_ns;
      const double rate = 1.0 / T;
      const double sa = config.imu.accel_noise_density * std::sqrt(rate);
      const double sg = config.imu.gyro_noise_density * std::sqrt(rate);
      const Eigen::Vector3d na(imu_rng.normal(), imu_rng.normal(), imu_rng.normal());
      const Eigen::Vector3d ng(imu_rng.normal(), imu_rng.normal(), imu_rng.normal());
      s.linear_acceleration = R_imu.transpose() * (a + Eigen::Vector3d(0, 0, kGravity)) + accel_bias + sa * na;
      s.angular_velocity = R_imu.transpose() * w + gyro_bias + sg * ng;
      s.orientation = Eigen::Quaterniond(R_imu);
      if (sink) sink->onImu(s);
    }
    if (steps % std::uint64_t(odom_every) == 0 && sink) {
      OdometrySample o;
      o.stamp_ns = now_ns;
      o.pose = P;
      o.linear_velocity = R.transpose() * v;
      o.angular_velocity = R.transpose() * w;
      o.command = Eigen::Vector2d(v_cmd, w_cmd);
      sink->onOdometry(o);
    }
    if (config.camera.enabled && steps % std::uint64_t(camera_every) == 0 && sink) {
      camera.render(caster, world, P, now_ns, camera_index++, frame);
      sink->onCamera(frame);
    }
  }
};

Simulator::Simulator(const SimConfig& config) : Simulator(config, World::generate(config)) {}
Simulator::Simulator(const SimConfig& config, World world) : impl_(std::make_unique<Impl>(config, std::move(world))) {}
Simulator::~Simulator() = default;

void Simulator::setSink(SensorSink* sink) { impl_->sink = sink; }
void Simulator::setCommand(double v, double omega) {
  const auto& vc = impl_->config.vehicle;
  impl_->v_cmd = std::isfinite(v) ? std::clamp(v, -vc.max_speed, vc.max_speed) : 0.0;
  impl_->w_cmd = std::isfinite(omega) ? std::clamp(omega, -vc.max_yaw_rate, vc.max_yaw_rate) : 0.0;
}
void Simulator::resetPose(double x, double y, double yaw) { impl_->place(x, y, yaw); }

std::string Simulator::placementProblem(double x, double y, double margin) const {
  std::ostringstream why;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(margin)) {
    why << "the pose (" << x << ", " << y << ") is not finite";
    return why.str();
  }
  const VehicleModel& m = impl_->model;
  const double r = 0.5 * std::hypot(m.chassis_size.x(), m.chassis_size.y()) + std::max(0.0, margin);
  const Terrain& T = impl_->world.terrain();
  if (x - r < T.x0() || y - r < T.y0() || x + r > T.xMax() || y + r > T.yMax()) {
    why << "(" << x << ", " << y << ") is off the map: the robot needs " << r << " m inside [" << T.x0() << ", "
        << T.xMax() << "] x [" << T.y0() << ", " << T.yMax() << "]";
    return why.str();
  }
  const auto& objects = impl_->world.objects();
  for (const std::uint32_t k : impl_->world.objectsNear(x, y, r)) {
    const SceneObject& o = objects[k];
    if (!o.solid || !isImpassable(o.label)) continue;
    const Eigen::Vector2d p(x, y), c = o.center.head<2>().cast<double>();
    double gap = 0;  // horizontal distance from the robot's centre to the object's footprint
    if (o.shape == ShapeType::kCapsule) {
      const Eigen::Vector2d axis(std::cos(double(o.yaw)), std::sin(double(o.yaw)));
      const double t = std::clamp((p - c).dot(axis), -double(o.size.y()), double(o.size.y()));
      gap = (p - (c + t * axis)).norm() - o.size.x();
    } else {
      gap = (p - c).norm() - o.horizontalRadius();
    }
    if (gap < r) {
      why << "(" << x << ", " << y << ") is inside an obstacle: " << semanticClass(o.label).name << " (object " << k
          << ") at (" << c.x() << ", " << c.y() << ") is " << std::max(0.0, gap) << " m from the robot's centre, less than "
          << r << " m";
      return why.str();
    }
  }
  return {};
}

void Simulator::step() { impl_->step(); }
void Simulator::run(double seconds) {
  const std::int64_t end = impl_->now_ns + std::int64_t(std::llround(seconds * 1e9));
  while (impl_->now_ns < end) impl_->step();
}
std::int64_t Simulator::timeNs() const { return impl_->now_ns; }
const std::vector<SimEvent>& Simulator::events() const { return impl_->events; }
std::uint64_t Simulator::cameraFrames() const { return impl_->camera_index; }
const SimConfig& Simulator::config() const { return impl_->config; }
const World& Simulator::world() const { return impl_->world; }
const VehicleModel& Simulator::vehicle() const { return impl_->model; }
const RgbdCamera& Simulator::camera() const { return impl_->camera; }
const RayCaster& Simulator::caster() const { return impl_->caster; }

VehicleState Simulator::state() const {
  VehicleState s;
  s.pose = impl_->pose();
  const Eigen::Matrix3d R = s.pose.linear();
  s.linear_velocity_world = eig(impl_->chassis->getLinearVelocity());
  s.angular_velocity_world = eig(impl_->chassis->getAngularVelocity());
  s.linear_velocity_body = R.transpose() * s.linear_velocity_world;
  s.angular_velocity_body = R.transpose() * s.angular_velocity_world;
  s.roll = std::atan2(R(2, 1), R(2, 2));
  s.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  s.yaw = std::atan2(R(1, 0), R(0, 0));
  s.wheels_in_contact = int(std::count(impl_->contact.begin(), impl_->contact.end(), true));
  s.in_high_grass = impl_->in_grass;
  return s;
}

}  // namespace trav_costmap::sim
