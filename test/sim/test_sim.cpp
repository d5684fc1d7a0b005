// Simulator tests: vehicle dynamics on flat ground, slopes, obstacles and grass; IMU at rest and on
// stones; the camera against a known box; determinism; presets; bad input.
#include <gtest/gtest.h>

#include "../common/sim_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "trav_costmap/core/rollover_risk.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/sim/camera.hpp"
#include "trav_costmap/sim/ray_caster.hpp"
#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::sim;

namespace {

SimConfig testConfig() { return trav_costmap::test::simTestConfig(); }

struct Recorder : SensorSink {
  std::vector<ImuSample> imu;
  std::vector<OdometrySample> odom;
  std::vector<std::vector<float>> depth;
  std::vector<std::vector<std::uint8_t>> rgb;
  void onImu(const ImuSample& s) override { imu.push_back(s); }
  void onOdometry(const OdometrySample& s) override { odom.push_back(s); }
  void onCamera(const CameraFrame& f) override {
    depth.push_back(f.depth);
    rgb.push_back(f.rgb);
  }
};

double meanForwardSpeed(Simulator& sim, double seconds) {
  double sum = 0;
  int n = 0;
  const std::int64_t end = sim.timeNs() + std::int64_t(seconds * 1e9);
  while (sim.timeNs() < end) {
    sim.step();
    sum += sim.state().linear_velocity_body.x();
    ++n;
  }
  return sum / n;
}

double variance(const std::vector<double>& v) {
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / v.size();
}

}  // namespace

TEST(SimVehicle, HoldsCommandedSpeedAndStops) {
  Simulator sim(testConfig(), makeFlatWorld(40));
  sim.resetPose(-15, 0, 0);
  sim.setCommand(0.8, 0);
  sim.run(4.0);
  const double v = meanForwardSpeed(sim, 2.0);
  EXPECT_NEAR(v, 0.8, 0.8 * 0.05);
  sim.setCommand(0, 0);
  sim.run(2.0);
  EXPECT_LT(sim.state().linear_velocity_world.norm(), 0.02);
  EXPECT_EQ(sim.state().wheels_in_contact, 4);
}

TEST(SimVehicle, TurnsInPlace) {
  Simulator sim(testConfig(), makeFlatWorld(20));
  sim.resetPose(0, 0, 0);
  sim.setCommand(0, 1.0);
  sim.run(3.0);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    sim.step();
    sum += sim.state().angular_velocity_body.z();
    ++n;
  }
  EXPECT_NEAR(sum / n, 1.0, 0.1);
  EXPECT_LT(sim.state().pose.translation().head<2>().norm(), 0.3);
}

TEST(SimImu, SpecificForceAtRestAndOnStones) {
  Recorder rest;
  {
    Simulator sim(testConfig(), makeFlatWorld(20));
    sim.setSink(&rest);
    sim.run(3.0);
  }
  std::vector<double> fz_rest;
  for (std::size_t k = 200; k < rest.imu.size(); ++k) fz_rest.push_back(rest.imu[k].linear_acceleration.z());
  ASSERT_GT(fz_rest.size(), 300u);
  EXPECT_NEAR(std::accumulate(fz_rest.begin(), fz_rest.end(), 0.0) / fz_rest.size(), 9.81, 0.05);
  EXPECT_NEAR(rest.imu.size() / 3.0, 200.0, 1.0);  // 200 Hz

  auto drive = [](std::vector<SceneObject> objects) {
    Recorder rec;
    Simulator sim(testConfig(), makeFlatWorld(30, 0, std::move(objects)));
    sim.setSink(&rec);
    sim.resetPose(-10, 0, 0);
    sim.setCommand(0.8, 0);
    sim.run(10.0);
    std::vector<double> fz;
    for (std::size_t k = 400; k < rec.imu.size(); ++k) fz.push_back(rec.imu[k].linear_acceleration.z());
    return variance(fz);
  };
  std::vector<SceneObject> stones;
  for (int i = 0; i < 400; ++i) {
    SceneObject s;
    s.shape = ShapeType::kEllipsoid;
    s.label = semantic::kStone;
    const double x = -8 + 0.04 * i + 0.013 * ((i * 7919) % 11), y = -0.6 + 0.3 * ((i * 31) % 5);
    s.center = Eigen::Vector3f(float(x), float(y), 0);
    s.size = Eigen::Vector3f(0.05f, 0.05f, 0.05f + 0.005f * (i % 4));
    stones.push_back(s);
  }
  const double var_flat = drive({});
  const double var_stones = drive(stones);
  EXPECT_GT(var_stones, 4.0 * var_flat) << "flat " << var_flat << " stones " << var_stones;
}

TEST(SimVehicle, ClimbsFifteenDegreesNotFortyFive) {
  auto progress = [](double tilt) {
    Simulator sim(testConfig(), makeFlatWorld(30, tilt));
    sim.resetPose(-8, 0, 0);
    sim.setCommand(0.8, 0);
    sim.run(8.0);
    return sim.state().pose.translation().x() + 8;
  };
  EXPECT_GT(progress(15), 4.0);
  EXPECT_LT(progress(45), 0.5);
}

namespace {
/// A round rock of radius `r` [m] centred at (x, y), partly buried in flat ground.
SceneObject rockAt(float x, float y, float r) {
  SceneObject rock;
  rock.shape = ShapeType::kEllipsoid;
  rock.label = semantic::kRock;
  rock.center = Eigen::Vector3f(x, y, 0.1f);
  rock.size = Eigen::Vector3f(r, r, r);
  return rock;
}
}  // namespace

TEST(SimVehicle, DrivingIntoARockIsACollision) {
  const SceneObject rock = rockAt(3, 0, 0.5f);
  Simulator sim(testConfig(), makeFlatWorld(20, 0, {rock}));
  sim.resetPose(0, 0, 0);
  sim.setCommand(0.8, 0);
  sim.run(6.0);
  ASSERT_FALSE(sim.events().empty());
  EXPECT_EQ(sim.events().front().type, EventType::kCollision);
  EXPECT_EQ(sim.events().front().label, semantic::kRock);
  EXPECT_LT(sim.state().pose.translation().x(), 3.0 - 0.5);
}

TEST(SimVehicle, PlacementIsRefusedInsideObstaclesAndOffTheMap) {
  const SceneObject rock = rockAt(3, 0, 0.5f);
  SceneObject log;  // a fallen trunk along y: its footprint is the capsule's, not a circle
  log.shape = ShapeType::kCapsule;
  log.label = semantic::kFallenTrunk;
  log.center = Eigen::Vector3f(-3, 0, 0.2f);
  log.size = Eigen::Vector3f(0.2f, 3.0f, 0);
  log.yaw = float(M_PI / 2);
  SceneObject stone = rockAt(0, 5, 0.05f);  // passable: never a reason to refuse
  stone.label = semantic::kStone;
  Simulator sim(testConfig(), makeFlatWorld(20, 0, {rock, log, stone}));
  EXPECT_EQ(sim.placementProblem(0, 0), "");
  EXPECT_EQ(sim.placementProblem(0, 5), "");
  EXPECT_NE(sim.placementProblem(3, 0).find("inside an obstacle: rock"), std::string::npos);
  EXPECT_NE(sim.placementProblem(2.3, 0.2).find("inside an obstacle"), std::string::npos);
  EXPECT_NE(sim.placementProblem(-3, 2.5).find("fallen_trunk"), std::string::npos);
  EXPECT_EQ(sim.placementProblem(-1.5, 2.5), "");   // beside the log, clear of it
  EXPECT_EQ(sim.placementProblem(-4.5, 0), "");
  EXPECT_NE(sim.placementProblem(9.8, 0).find("off the map"), std::string::npos);
  EXPECT_NE(sim.placementProblem(0, -30).find("off the map"), std::string::npos);
  EXPECT_NE(sim.placementProblem(std::nan(""), 0).find("not finite"), std::string::npos);
}

TEST(SimVehicle, ResetRearmsTheLeftMapEvent) {
  Simulator sim(testConfig(), makeFlatWorld(8));
  auto leftMap = [&sim] {
    return std::count_if(sim.events().begin(), sim.events().end(),
                         [](const SimEvent& e) { return e.type == EventType::kLeftMap; });
  };
  sim.resetPose(2, 0, 0);
  sim.setCommand(1.0, 0);
  sim.run(4.0);
  EXPECT_EQ(leftMap(), 1);
  sim.resetPose(2, 0, 0);
  sim.setCommand(1.0, 0);
  sim.run(4.0);
  EXPECT_EQ(leftMap(), 2);
}

TEST(SimVehicle, HighGrassSlowsButPasses) {
  SceneObject grass;
  grass.shape = ShapeType::kGrass;
  grass.label = semantic::kHighGrass;
  grass.solid = false;
  grass.center = Eigen::Vector3f(4, 0, 0.4f);
  grass.size = Eigen::Vector3f(2, 2, 0.5f);
  grass.grass_height = 0.8f;
  Simulator sim(testConfig(), makeFlatWorld(30, 0, {grass}));
  sim.resetPose(-4, 0, 0);
  sim.setCommand(0.8, 0);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 200 * 20; ++k) {
    sim.step();
    const auto s = sim.state();
    if (s.in_high_grass && s.pose.translation().x() > 3 && s.pose.translation().x() < 5) {
      sum += s.linear_velocity_body.x();
      ++n;
    }
  }
  ASSERT_GT(n, 0) << "never inside the grass";
  EXPECT_LT(sum / n, 0.8 * 0.93);
  EXPECT_GT(sim.state().pose.translation().x(), 7.0);
  for (const auto& e : sim.events()) EXPECT_NE(e.type, EventType::kCollision);
}

TEST(SimCamera, HitsABoxAtTheRightDepthAndClass) {
  SceneObject box;
  box.shape = ShapeType::kBox;
  box.label = semantic::kRock;
  box.center = Eigen::Vector3f(3.5f, 0, 1.0f);  // near face at x = 3.0
  box.size = Eigen::Vector3f(0.5f, 1.0f, 1.0f);
  World world = makeFlatWorld(20, 0, {box});
  RayCaster caster(world);
  CameraConfig cc;
  cc.width = 64;
  cc.height = 48;
  cc.noise_subpixel = 0;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0, 0, 1.0);
  RgbdCamera cam(cc, mount, 1);
  CameraFrame f;
  cam.render(caster, world, Eigen::Isometry3d::Identity(), 0, 0, f);
  const std::size_t centre = std::size_t(24) * 64 + 32;
  EXPECT_NEAR(f.depth[centre], 3.0, 1e-3);
  EXPECT_EQ(f.semantic[centre], semantic::kRock);
  // A ray to the floor below the box sees ground at the analytic distance.
  const std::size_t bottom = std::size_t(47) * 64 + 32;
  const double vy = (47 + 0.5 - f.cy) / f.fy;  // tan of the depression angle
  EXPECT_NEAR(f.depth[bottom], 1.0 / vy, 2e-2);
  EXPECT_EQ(f.semantic[bottom], semantic::kGround);
  ASSERT_FALSE(f.cloud.empty());
  bool found = false;
  for (const auto& p : f.cloud)
    if (std::abs(p.y) < 0.05 && std::abs(p.z - 1.0) < 0.05 && p.label == semantic::kRock) {
      EXPECT_NEAR(p.x, 3.0, 1e-3);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(SimCamera, GrassReturnsPointsInsideItsVolume) {
  SceneObject grass;
  grass.shape = ShapeType::kGrass;
  grass.label = semantic::kHighGrass;
  grass.solid = false;
  grass.center = Eigen::Vector3f(4, 0, 0.4f);
  grass.size = Eigen::Vector3f(1.5f, 1.5f, 0.5f);
  grass.grass_height = 0.8f;
  World world = makeFlatWorld(20, 0, {grass});
  RayCaster caster(world);
  int hits = 0;
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 2000; ++k) {
    RayHit h;
    const Eigen::Vector3f o(0, 0, 0.4f), d(1, 0, 0);
    if (caster.cast(o, d, 0, 20, std::uint64_t(k), h) && h.label == semantic::kHighGrass) {
      ++hits;
      lo = std::min(lo, double(h.t));
      hi = std::max(hi, double(h.t));
    }
  }
  EXPECT_GT(hits, 1900);           // 3 m of grass at 6 returns/m: nearly every ray returns
  EXPECT_GE(lo, 2.5 - 1e-3);       // never in front of the volume
  EXPECT_GT(hi, 2.9);              // and spread into it, not a wall
  EXPECT_LE(hi, 5.5 + 1e-3);
}

TEST(SimDeterminism, SameSeedIsBitIdentical) {
  auto run = [](Recorder& rec) {
    SimConfig c = loadSimConfig("forest", 7);
    c.camera.width = 80;
    c.camera.height = 60;
    Simulator sim(c);
    sim.setSink(&rec);
    PurePursuit pp(routeWaypoints(c.routes.at("loop"), sim.world(), {c.start_x, c.start_y}), 0.8, 1.5);
    for (int k = 0; k < 600; ++k) {
      const auto s = sim.state();
      const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
      sim.setCommand(v, w);
      sim.step();
    }
  };
  Recorder a, b;
  run(a);
  run(b);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  ASSERT_EQ(a.depth.size(), b.depth.size());
  ASSERT_GT(a.depth.size(), 20u);
  for (std::size_t k = 0; k < a.imu.size(); ++k) {
    ASSERT_EQ(std::memcmp(a.imu[k].linear_acceleration.data(), b.imu[k].linear_acceleration.data(), 24), 0) << k;
    ASSERT_EQ(std::memcmp(a.imu[k].angular_velocity.data(), b.imu[k].angular_velocity.data(), 24), 0) << k;
  }
  for (std::size_t k = 0; k < a.odom.size(); ++k)
    ASSERT_EQ(std::memcmp(a.odom[k].pose.data(), b.odom[k].pose.data(), sizeof(double) * 16), 0) << k;
  for (std::size_t k = 0; k < a.depth.size(); ++k) {
    ASSERT_EQ(a.depth[k], b.depth[k]) << k;
    ASSERT_EQ(a.rgb[k], b.rgb[k]) << k;
  }
  // It moved and saw something.
  EXPECT_GT((a.odom.back().pose.translation() - a.odom.front().pose.translation()).norm(), 1.0);
}

TEST(SimWorld, PresetsMatchTheirDescription) {
  const SimConfig hill = loadSimConfig("hill", 3);
  const World hw = World::generate(hill);
  // Slopes of the hill: steep somewhere, yet a steep rugged hillside, not cliffs.
  std::vector<float> slopes;
  const Terrain& t = hw.terrain();
  for (int j = 0; j + 1 < t.ny(); j += 5)
    for (int i = 0; i + 1 < t.nx(); i += 5) slopes.push_back(std::acos(t.normal(float(t.x0() + i * t.resolution() + 0.03), float(t.y0() + j * t.resolution() + 0.03)).z()) * 180 / M_PI);
  std::sort(slopes.begin(), slopes.end());
  const double p99 = slopes[slopes.size() * 99 / 100];
  EXPECT_GT(p99, 25.0);
  EXPECT_LT(p99, 45.0);
  const SimConfig forest = loadSimConfig("forest", 3);
  const World fw = World::generate(forest);
  std::array<int, kNumSemanticClasses> count{};
  for (const auto& o : fw.objects()) ++count[o.label];
  EXPECT_GT(count[semantic::kTrunk], 150);
  EXPECT_GT(count[semantic::kFallenTrunk], 5);
  EXPECT_GT(count[semantic::kStone], 500);
  EXPECT_GT(count[semantic::kHighGrass], 10);
  EXPECT_GT(count[semantic::kBush], 20);
  EXPECT_LT(fw.terrain().maxHeight() - fw.terrain().minHeight(), 3.0);
  // Same seed, same world; another seed, another world.
  const World fw2 = World::generate(forest);
  ASSERT_EQ(fw.objects().size(), fw2.objects().size());
  EXPECT_EQ(fw.terrain().heights(), fw2.terrain().heights());
  EXPECT_NE(World::generate(loadSimConfig("forest", 4)).terrain().heights(), fw.terrain().heights());
}

TEST(SimWorld, GroundTruthMarksSolidObjects) {
  SceneObject rock;
  rock.shape = ShapeType::kEllipsoid;
  rock.label = semantic::kRock;
  rock.center = Eigen::Vector3f(1, 1, 0);
  rock.size = Eigen::Vector3f(0.5f, 0.5f, 0.4f);
  SceneObject grass = rock;
  grass.shape = ShapeType::kGrass;
  grass.label = semantic::kHighGrass;
  grass.solid = false;
  grass.center = Eigen::Vector3f(-2, -2, 0.3f);
  const GroundTruthGrid g = groundTruthGrid(makeFlatWorld(10, 0, {rock, grass}), 0.1);
  auto at = [&](double x, double y) { return std::size_t(int((y - g.y0) / 0.1)) * g.cols + int((x - g.x0) / 0.1); };
  EXPECT_EQ(g.label[at(1.02, 1.02)], semantic::kRock);
  EXPECT_EQ(g.traversable[at(1.02, 1.02)], 0);
  EXPECT_EQ(g.label[at(-2.02, -2.02)], semantic::kHighGrass);
  EXPECT_EQ(g.traversable[at(-2.02, -2.02)], 1);
  EXPECT_EQ(g.traversable[at(3.05, -3.05)], 1);
  EXPECT_EQ(g.label[at(3.05, -3.05)], semantic::kGround);
  const int blocked = int(std::count(g.traversable.begin(), g.traversable.end(), 0));
  EXPECT_NEAR(blocked, M_PI * 0.25 / 0.01, 12);  // the rock's projection, r = 0.5 m
}

TEST(SimWorld, GroundTruthLeavesOutThePartOfARockUnderTheSlope) {
  // A rock centred on a 20-degree slope (ground z = x tan 20°, rising along +x), its centre at the
  // ground: uphill its surface dips under the terrain before its rim, downhill it stands out.
  const double k = std::tan(20.0 * M_PI / 180.0);
  SceneObject rock;
  rock.shape = ShapeType::kEllipsoid;
  rock.label = semantic::kRock;
  rock.center = Eigen::Vector3f(1.0f, 1.0f, float(k * 1.0));
  rock.size = Eigen::Vector3f(0.5f, 0.5f, 0.2f);
  // A fallen trunk lying across the slope (axis along y), sunk by half its radius.
  SceneObject trunk;
  trunk.shape = ShapeType::kCapsule;
  trunk.label = semantic::kFallenTrunk;
  trunk.yaw = float(M_PI / 2);
  trunk.center = Eigen::Vector3f(-2.0f, 0.0f, float(k * -2.0 + 0.1));
  trunk.size = Eigen::Vector3f(0.2f, 1.0f, 0.2f);
  const GroundTruthGrid g = groundTruthGrid(makeFlatWorld(10, 20.0, {rock, trunk}), 0.1);
  auto at = [&](double x, double y) { return std::size_t(int((y - g.y0) / 0.1)) * g.cols + int((x - g.x0) / 0.1); };
  // Uphill at 0.4 m: the rock's top is 0.12 m above the centre, the ground 0.15 m: under the terrain.
  EXPECT_LT(rock.topAbove(1.45, 1.05), float(k * 1.45));
  EXPECT_EQ(g.traversable[at(1.42, 1.02)], 1);
  EXPECT_EQ(g.label[at(1.42, 1.02)], semantic::kGround);
  // Downhill at 0.4 m and at the centre: above the ground.
  EXPECT_EQ(g.traversable[at(0.62, 1.02)], 0);
  EXPECT_EQ(g.traversable[at(1.02, 1.02)], 0);
  EXPECT_EQ(g.label[at(1.02, 1.02)], semantic::kRock);
  // The trunk: its axis 0.1 m above the ground; where it is sunk it still blocks a band around
  // the axis, and nothing beyond its radius.
  EXPECT_EQ(g.traversable[at(-1.98, 0.02)], 0);
  EXPECT_EQ(g.traversable[at(-1.98, 0.92)], 0);
  EXPECT_EQ(g.traversable[at(-2.48, 0.02)], 1);
  EXPECT_EQ(rock.topAbove(3.0, 3.0), -std::numeric_limits<float>::infinity());
  // Against the same rock on flat ground (its whole disc): a crescent on the uphill side is left out.
  SceneObject flat_rock = rock;
  flat_rock.center.z() = 0.0f;
  const GroundTruthGrid flat = groundTruthGrid(makeFlatWorld(10, 0.0, {flat_rock}), 0.1);
  auto rockCells = [](const GroundTruthGrid& grid) {
    int n = 0;
    for (std::size_t i = 0; i < grid.traversable.size(); ++i) n += grid.traversable[i] == 0 && grid.label[i] == semantic::kRock;
    return n;
  };
  EXPECT_NEAR(rockCells(flat), M_PI * 0.25 / 0.01, 12);
  EXPECT_LT(rockCells(g), rockCells(flat) - 3);
  EXPECT_GT(rockCells(g), 0.8 * rockCells(flat));
}

TEST(SimBadInput, ErrorsNameTheProblem) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<no exception>");
  };
  EXPECT_NE(message([] { loadSimConfig("desert", 1); }).find("unknown scene preset 'desert'"), std::string::npos);
  SimConfig c = testConfig();
  EXPECT_NE(message([&] { applyYamlText("terrain: {size_x: [1, 2", "bad.yaml", c); }).find("bad.yaml: malformed YAML"),
            std::string::npos);
  EXPECT_NE(message([&] { applyYamlText("terrain: {sise_x: 3}", "typo.yaml", c); }).find("'terrain.sise_x'"),
            std::string::npos);
  EXPECT_NE(message([&] { applyYamlText("camera: {width: abc}", "t.yaml", c); }).find("camera.width"), std::string::npos);
  c = testConfig();
  c.camera.width = 0;
  EXPECT_NE(message([&] { c.validate(); }).find("camera.width"), std::string::npos);
  c = testConfig();
  c.objects.rocks.radius_min = -1;
  EXPECT_NE(message([&] { c.validate(); }).find("objects.rocks.radius_min"), std::string::npos);
  c = testConfig();
  c.terrain.size_x = -5;
  EXPECT_NE(message([&] { World::generate(c); }).find("terrain.size_x"), std::string::npos);
  const std::string urdf = R"(<robot name="r"><link name="base_link"><inertial><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
      <collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>)";
  EXPECT_NE(message([&] { parseVehicleModel(urdf, "two.urdf"); }).find("missing link 'front_left_wheel'"),
            std::string::npos);
  EXPECT_NE(message([&] { parseVehicleModel("<robot", "x.urdf"); }).find("x.urdf"), std::string::npos);
  EXPECT_NE(message([&] { loadVehicleModel("/nonexistent.urdf"); }).find("/nonexistent.urdf"), std::string::npos);
  c = testConfig();
  c.vehicle.urdf = "/nonexistent.urdf";
  EXPECT_NE(message([&] { Simulator s(c, makeFlatWorld(10)); }).find("/nonexistent.urdf"), std::string::npos);
}

TEST(SimVehicle, UrdfGivesHuskyNumbers) {
  const VehicleModel m = loadVehicleModel(defaultDataDir() + "/urdf/husky_like.urdf");
  EXPECT_NEAR(m.wheelbase, 0.512, 1e-6);
  EXPECT_NEAR(m.track, 0.571, 1e-6);
  EXPECT_NEAR(m.wheel_radius, 0.1651, 1e-6);
  EXPECT_NEAR(m.base_height, 0.132, 1e-3);
  EXPECT_NEAR(m.totalMass(), 56.6, 0.1);
}

TEST(SimCamera, TerrainMarchAgreesWithADenseMarch) {
  // The tile skipping and Lipschitz steps must find the same first hit as a 5 mm brute-force march.
  const World world = World::generate(loadSimConfig("hill", 5));
  const Terrain& T = world.terrain();
  RayCaster caster(world);
  std::uint64_t state = 12345;
  auto uni = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / 9007199254740992.0;
  };
  int hits = 0;
  for (int k = 0; k < 600; ++k) {
    const float x = float(-20 + 40 * uni()), y = float(-20 + 40 * uni());
    const Eigen::Vector3f o(x, y, T.height(x, y) + 0.3f + 3.0f * float(uni()));
    const double yaw = 2 * M_PI * uni(), dip = 0.1 - 0.6 * uni();
    const Eigen::Vector3f d = Eigen::Vector3f(float(std::cos(yaw)), float(std::sin(yaw)), float(dip)).normalized();
    float t_fast = -1;
    const bool fast = caster.castTerrain(o, d, 0.1f, 8.0f, t_fast);
    float t_ref = -1;
    for (float t = 0.1f; t <= 8.0f; t += 0.005f) {
      const Eigen::Vector3f p = o + t * d;
      if (p.z() <= T.height(p.x(), p.y())) {
        t_ref = t;
        break;
      }
    }
    ASSERT_EQ(fast, t_ref >= 0) << "ray " << k;
    if (fast) {
      ++hits;
      // On the surface (within the march's 2 mm tolerance), and not past the first crossing.
      const Eigen::Vector3f p = o + t_fast * d;
      EXPECT_NEAR(p.z(), T.height(p.x(), p.y()), 3e-3) << "ray " << k;
      EXPECT_LE(t_fast, t_ref + 0.006) << "ray " << k;
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(SimEvents, StuckAgainstAWallAndRolloverOnASideSlope) {
  SceneObject wall;
  wall.shape = ShapeType::kBox;
  wall.label = semantic::kRock;
  wall.center = Eigen::Vector3f(2, 0, 0.5f);
  wall.size = Eigen::Vector3f(0.2f, 3, 1);
  SimConfig c = testConfig();
  c.events.stuck_time = 3.0;
  {
    Simulator sim(c, makeFlatWorld(20, 0, {wall}));
    sim.setCommand(0.8, 0);
    sim.run(8.0);
    bool collision = false, stuck = false;
    for (const auto& e : sim.events()) {
      collision |= e.type == EventType::kCollision;
      stuck |= e.type == EventType::kStuck;
    }
    EXPECT_TRUE(collision);
    EXPECT_TRUE(stuck);
  }
  {
    // Across a 60° slope (heading along y) the vehicle tips over sideways.
    Simulator sim(c, makeFlatWorld(30, 60));
    sim.resetPose(0, 0, M_PI / 2);
    sim.run(3.0);
    bool rollover = false;
    for (const auto& e : sim.events()) rollover |= e.type == EventType::kRollover;
    EXPECT_TRUE(rollover);
  }
  {
    Simulator sim(c, makeFlatWorld(20));
    sim.setCommand(0.8, 0.3);
    sim.run(5.0);
    EXPECT_TRUE(sim.events().empty()) << sim.events().front().describe();
  }
}

TEST(SimRoutes, TrailsOfBothScenesAreDrivable) {
  for (const std::string preset : {"forest", "hill"}) {
    SimConfig c = loadSimConfig(preset, 1);
    c.camera.enabled = false;
    Simulator sim(c);
    const auto wps = routeWaypoints(c.routes.at("trail"), sim.world(), {c.start_x, c.start_y});
    ASSERT_GE(wps.size(), 2u);
    sim.resetPose(wps[0].x(), wps[0].y(), std::atan2(wps[1].y() - wps[0].y(), wps[1].x() - wps[0].x()));
    PurePursuit pp(wps, 0.8, 1.5);
    for (int k = 0; k < 200 * 30; ++k) {
      const auto s = sim.state();
      const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
      sim.setCommand(v, w);
      sim.step();
    }
    for (const auto& e : sim.events()) ADD_FAILURE() << preset << ": " << e.describe();
    EXPECT_GT((sim.state().pose.translation().head<2>() - wps[0]).norm(), 15.0) << preset;
  }
}

TEST(SimConfigFiles, OverrideFileAppliesOverThePreset) {
  const std::string path = ::testing::TempDir() + "trav_sim_override.yaml";
  {
    std::ofstream f(path);
    f << "camera: {width: 160, height: 120, rate: 5}\nobjects:\n  rocks: {density: 3.0}\n"
         "routes:\n  mine: {speed: 0.5, waypoints: [[0, 0], [5, 0]]}\n";
  }
  const SimConfig base = loadSimConfig("forest", 9);
  const SimConfig c = loadSimConfig("forest", 9, path);
  EXPECT_EQ(c.camera.width, 160);
  EXPECT_EQ(c.camera.height, 120);
  EXPECT_DOUBLE_EQ(c.camera.rate, 5.0);
  EXPECT_DOUBLE_EQ(c.objects.rocks.density, 3.0);
  EXPECT_DOUBLE_EQ(c.objects.rocks.radius_min, base.objects.rocks.radius_min);  // untouched keys stay
  EXPECT_DOUBLE_EQ(c.terrain.amplitude, base.terrain.amplitude);
  ASSERT_TRUE(c.routes.count("mine"));
  EXPECT_EQ(c.routes.at("mine").waypoints.size(), 2u);
  EXPECT_TRUE(c.routes.count("trail"));  // the preset's routes are kept
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.preset, "forest");
}

TEST(SimRoutes, PurePursuitReachesTheWaypoints) {
  Simulator sim(testConfig(), makeFlatWorld(30));
  sim.resetPose(0, 0, 0);
  const std::vector<Eigen::Vector2d> wps{{0, 0}, {5, 0}, {5, 5}, {0, 5}};
  PurePursuit pp(wps, 0.8, 1.0);
  double max_dev = 0;
  for (int k = 0; k < 200 * 40 && !pp.done(); ++k) {
    const auto s = sim.state();
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    sim.setCommand(v, w);
    sim.step();
    // Distance to the polyline.
    const Eigen::Vector2d p = sim.state().pose.translation().head<2>();
    double d = 1e9;
    for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
      const Eigen::Vector2d ab = wps[i + 1] - wps[i];
      const double t = std::clamp((p - wps[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (wps[i] + t * ab - p).norm());
    }
    max_dev = std::max(max_dev, d);
  }
  EXPECT_TRUE(pp.done());
  EXPECT_LT((sim.state().pose.translation().head<2>() - wps.back()).norm(), 0.35);
  EXPECT_LT(max_dev, 0.8);
  EXPECT_THROW(PurePursuit({}, 0.8, 1.0), std::invalid_argument);
}

TEST(SimImu, LeverArmOfAnOffsetMount) {
  // An IMU 0.3 m ahead of the centre of a vehicle turning in place at ω feels −ω²·0.3 along x.
  std::ifstream in(defaultDataDir() + "/urdf/husky_like.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string urdf = ss.str();
  const std::string from = "<child link=\"imu_link\"/>\n    <origin xyz=\"0 0 0\"/>";
  const auto pos = urdf.find(from);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, from.size(), "<child link=\"imu_link\"/>\n    <origin xyz=\"0.3 0 0\"/>");
  const std::string path = ::testing::TempDir() + "husky_imu_offset.urdf";
  std::ofstream(path) << urdf;
  SimConfig c = testConfig();
  c.vehicle.urdf = path;
  c.imu.accel_noise_density = 0;
  c.imu.accel_bias_sigma = 0;
  Recorder rec;
  Simulator sim(c, makeFlatWorld(20));
  sim.setSink(&rec);
  sim.setCommand(0, 1.5);
  sim.run(4.0);
  double fx = 0, w = 0;
  int n = 0;
  for (std::size_t k = rec.imu.size() - 200; k < rec.imu.size(); ++k, ++n) {
    fx += rec.imu[k].linear_acceleration.x();
    w += rec.imu[k].angular_velocity.z();
  }
  fx /= n;
  w /= n;
  EXPECT_NEAR(w, 1.5, 0.1);
  EXPECT_NEAR(fx, -w * w * 0.3, 0.08);
}

TEST(SimCamera, ThreadedRenderingGivesTheSameFrame) {
  SimConfig c = loadSimConfig("forest", 4);
  c.camera.width = 96;
  c.camera.height = 72;
  const World world = World::generate(c);
  RayCaster caster(world);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-20, 0, world.terrain().height(-20, 0) + 0.132);
  CameraFrame one, many;
  RgbdCamera(c.camera, Eigen::Isometry3d::Identity(), 3).render(caster, world, pose, 0, 5, one);
  c.camera.threads = 3;
  RgbdCamera(c.camera, Eigen::Isometry3d::Identity(), 3).render(caster, world, pose, 0, 5, many);
  EXPECT_EQ(one.depth, many.depth);
  EXPECT_EQ(one.rgb, many.rgb);
  EXPECT_EQ(one.semantic, many.semantic);
  ASSERT_EQ(one.cloud.size(), many.cloud.size());
  ASSERT_GT(one.cloud.size(), 1000u);
  for (std::size_t k = 0; k < one.cloud.size(); ++k) {
    ASSERT_EQ(one.cloud[k].x, many.cloud[k].x);
    ASSERT_EQ(one.cloud[k].label, many.cloud[k].label);
  }
}

// The RGB image must not be a colour lookup (issue 9): classify every pixel of forest and hill frames
// by the nearest class mean colour (the best a lookup can do with the frames' own statistics) and
// require it to fail often, above all among the greens (grass, bush, canopy). Shadows change the
// colours only.
TEST(SimCamera, RgbIsNotAColourLookupAndShadowsChangeOnlyColour) {
  std::vector<std::array<double, 3>> pix;
  std::vector<int> lab;
  std::vector<std::uint8_t> with_shadows, without;
  // The depth and the cloud must not depend on the shadows (the evaluation turns them off where
  // nothing reads the RGB image).
  std::vector<float> depth[2], cloud[2];
  for (const char* scene : {"forest", "hill"}) {
    for (bool shadows : {true, false}) {
      SimConfig c = loadSimConfig(scene, 7, "", defaultDataDir());
      c.camera.width = 160;
      c.camera.height = 120;
      c.camera.rate = 2;
      c.camera.shadows = shadows;
      c.validate();
      Simulator sim(c);
      struct Frames : SensorSink {
        std::vector<CameraFrame> f;
        void onCamera(const CameraFrame& x) override { f.push_back(x); }
      } frames;
      sim.setSink(&frames);
      sim.setCommand(0.8, 0.2);
      sim.run(2.6);
      ASSERT_GE(frames.f.size(), 4u);
      for (const auto& f : frames.f) {
        std::vector<float>& d = depth[shadows], &pts = cloud[shadows];
        d.insert(d.end(), f.depth.begin(), f.depth.end());
        for (const auto& p : f.cloud.points) pts.insert(pts.end(), {p.x, p.y, p.z, float(p.label), float(p.rgba)});
        if (!shadows) {
          without.insert(without.end(), f.rgb.begin(), f.rgb.end());
          continue;
        }
        with_shadows.insert(with_shadows.end(), f.rgb.begin(), f.rgb.end());
        for (std::size_t i = 0; i < f.semantic.size(); ++i) {
          if (f.semantic[i] == semantic::kUnknown) continue;
          pix.push_back({double(f.rgb[3 * i]), double(f.rgb[3 * i + 1]), double(f.rgb[3 * i + 2])});
          lab.push_back(f.semantic[i]);
        }
      }
    }
  }
  ASSERT_EQ(with_shadows.size(), without.size());
  EXPECT_NE(with_shadows, without) << "shadows changed nothing";
  EXPECT_GT(cloud[1].size(), 1000u);
  // memcmp-like equality: NaN depths (no return) compare equal bit for bit.
  ASSERT_EQ(depth[0].size(), depth[1].size());
  EXPECT_EQ(0, std::memcmp(depth[0].data(), depth[1].data(), depth[0].size() * sizeof(float))) << "shadows changed the depth";
  EXPECT_EQ(cloud[0], cloud[1]) << "shadows changed the cloud";
  std::array<std::array<double, 3>, kNumSemanticClasses> mean{};
  std::array<double, kNumSemanticClasses> count{};
  for (std::size_t k = 0; k < pix.size(); ++k) {
    for (int c = 0; c < 3; ++c) mean[std::size_t(lab[k])][std::size_t(c)] += pix[k][std::size_t(c)];
    count[std::size_t(lab[k])] += 1;
  }
  for (std::size_t id = 0; id < kNumSemanticClasses; ++id)
    for (auto& m : mean[id]) m = count[id] > 0 ? m / count[id] : 1e9;
  std::size_t right = 0, greens = 0, greens_right = 0;
  for (std::size_t k = 0; k < pix.size(); ++k) {
    std::size_t best = 0;
    double best_d = INFINITY;
    for (std::size_t id = 1; id < kNumSemanticClasses; ++id) {
      if (count[id] == 0) continue;
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::pow(pix[k][std::size_t(c)] - mean[id][std::size_t(c)], 2);
      if (d < best_d) {
        best_d = d;
        best = id;
      }
    }
    right += best == std::size_t(lab[k]);
    const int l = lab[k];
    if (l == semantic::kLowGrass || l == semantic::kHighGrass || l == semantic::kBush || l == semantic::kCanopy) {
      ++greens;
      greens_right += best == std::size_t(l);
    }
  }
  ASSERT_GT(greens, 1000u) << "the frames should show vegetation";
  const double acc = double(right) / double(pix.size()), green_acc = double(greens_right) / double(greens);
  RecordProperty("colour_lookup_accuracy", std::to_string(acc));
  RecordProperty("colour_lookup_accuracy_greens", std::to_string(green_acc));
  EXPECT_LT(acc, 0.8) << "a nearest-mean colour lookup labels " << acc << " of the pixels right";
  EXPECT_LT(green_acc, 0.7) << "grass, bush and canopy are separable by colour alone";
}

TEST(SimVehicle, StabilityGeometryFromTheUrdf) {
  const VehicleModel m = loadVehicleModel(defaultDataDir() + "/urdf/husky_like.urdf");
  // Chassis 46.034 kg with its centre of mass 0.062 m above base_link (0.1323 m up), four 2.637 kg
  // wheels at their axle height (the wheel radius 0.1651 m).
  const double expected = (46.034 * (0.13228 + 0.062) + 4 * 2.637 * 0.1651) / (46.034 + 4 * 2.637);
  EXPECT_NEAR(m.comHeight(), expected, 1e-4);
  const StabilityGeometry g = m.stability();
  EXPECT_NEAR(g.half_track, 0.2855, 1e-6);
  EXPECT_NEAR(g.half_wheelbase, 0.256, 1e-6);
  EXPECT_NEAR(staticStabilityAngle(g) * 180 / M_PI, 53.6, 0.1);
}

TEST(SimVehicle, ClimbableStepFromTheUrdfIsTheSafetyNetDefault) {
  const VehicleModel m = loadVehicleModel(defaultDataDir() + "/urdf/husky_like.urdf");
  // The chassis box's bottom is at base_link, 0.1323 m above the ground: the clearance is below
  // the wheel radius, so it limits the step.
  EXPECT_NEAR(m.groundClearance(), 0.13228, 1e-4);
  EXPECT_NEAR(m.climbableStep(), m.groundClearance(), 1e-12);
  VehicleModel high = m;
  high.base_height = 0.3;
  EXPECT_NEAR(high.climbableStep(), high.wheel_radius, 1e-12) << "a high chassis: the wheel limits the step";
  // The costmap's default is this vehicle's step, rounded down to the centimetre.
  EXPECT_NEAR(SafetyNetConfig{}.max_step, std::floor(100 * m.climbableStep()) / 100, 1e-9);
}

TEST(SimRoutes, DriveVariationChangesSpeedAndTurnsSharplyReproducibly) {
  DriveVariationConfig c;
  c.min_speed = 0.2;
  c.max_speed = 1.0;
  DriveVariation a(c, 7), b(c, 7), other(c, 8);
  double lo = 10, hi = 0, turning = 0;
  int changes = 0, differs = 0;
  double last = -1;
  for (int k = 0; k < 6000; ++k) {  // 600 s at 10 Hz
    const double t = 0.1 * k;
    const double v = a.speed(t), w = a.turnRate(t);
    ASSERT_EQ(v, b.speed(t));
    ASSERT_EQ(w, b.turnRate(t));
    differs += v != other.speed(t);
    ASSERT_GE(v, 0.2);
    ASSERT_LE(v, 1.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    changes += last >= 0 && v != last;
    last = v;
    if (w != 0) {
      EXPECT_GE(std::abs(w), 1.0);
      EXPECT_LE(std::abs(w), 2.0);
      turning += 0.1;
    }
  }
  EXPECT_LT(lo, 0.35);
  EXPECT_GT(hi, 0.85);
  EXPECT_GT(changes, 600 / 6 - 10);  // a change every 2-6 s
  EXPECT_LT(changes, 600 / 2 + 10);
  EXPECT_GT(differs, 3000);          // another seed, another drive
  // About 6 turns a minute of 0.45 s on average: 27 s of turning in 600 s.
  EXPECT_GT(turning, 10.0);
  EXPECT_LT(turning, 50.0);
  c.max_speed = 0.1;
  EXPECT_THROW(DriveVariation(c, 1), std::invalid_argument);
}
