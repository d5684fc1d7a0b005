// oracle_grid_node: the navigation experiments' upper bound on the ROS graph. It builds the same
// world as trav_sim_node (the scene preset, seed and override), computes the oracle's costmap of the
// whole world (eval::worldOracle: the ground truth's obstacles and the ground steeper than the
// vehicle climbs lethal, t = 1 − slope / climb limit elsewhere) and publishes it as a
// trav_costmap/TraversabilityMap in the world (odom) frame, so that move_base's traversability
// layers plan on it as they would on traversability_node's ~grid (trav_eval --navigator move_base
// --methods oracle; launch_docs/evaluation.md).
#include <iostream>
#include <string>

#include <ros/ros.h>

#include "trav_costmap/TraversabilityMap.h"
#include "trav_costmap/eval/oracle_grid.hpp"
#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/sim/simulator.hpp"

namespace {

constexpr const char* kUsage = R"(usage: rosrun trav_costmap oracle_grid_node [_param:=value ...]

Publishes the oracle's costmap of a simulated world on ~grid (trav_costmap/TraversabilityMap, the
whole world, every cell known), again every 1/rate seconds with the current time, so that a
traversability layer reading it never finds it stale.

Private parameters (defaults in brackets); the first four must be trav_sim_node's:
  ~scene      scene preset: forest, hill [forest]
  ~seed       scene seed [1]
  ~override   YAML override file applied over the preset [none]
  ~urdf       robot URDF [the scene's]
  ~frame_id   the world's frame [odom]
  ~rate       [Hz] publishing rate [2.0]
Details: launch_docs/evaluation.md ("The oracle")
)";

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  ros::init(argc, argv, "oracle_grid_node");
  ros::NodeHandle pnh("~");
  try {
    using namespace trav_costmap;
    const int seed = pnh.param("seed", 1);
    if (seed < 0) throw std::invalid_argument("~seed must be >= 0, got " + std::to_string(seed));
    sim::SimConfig config = sim::loadSimConfig(pnh.param<std::string>("scene", "forest"), std::uint64_t(seed),
                                               pnh.param<std::string>("override", ""));
    const std::string urdf = pnh.param<std::string>("urdf", "");
    if (!urdf.empty()) config.vehicle.urdf = urdf;
    config.validate();
    const double rate = pnh.param("rate", 2.0);
    if (!(rate > 0.0 && rate <= 50.0)) throw std::invalid_argument("~rate must be in (0, 50] Hz");
    const std::string frame = pnh.param<std::string>("frame_id", "odom");

    const sim::World world = sim::World::generate(config);
    const eval::WorldOracle oracle = eval::worldOracle(config, world, sim::loadVehicleModel(config.vehicle.urdf));
    const TraversabilityGrid grid = eval::oracleTraversabilityGrid(oracle);
    ros::Publisher pub = pnh.advertise<trav_costmap::TraversabilityMap>("grid", 1);
    ROS_INFO("oracle_grid_node: %d x %d cells at %.2f m of scene '%s' seed %d on %s every %.2f s", grid.cols(),
             grid.rows(), grid.geometry().resolution, pnh.param<std::string>("scene", "forest").c_str(), seed,
             pub.getTopic().c_str(), 1.0 / rate);
    ros::Time::waitForValid();  // under use_sim_time: trav_sim_node's first /clock
    trav_costmap::TraversabilityMap msg;
    ros::Rate r(rate);
    while (ros::ok()) {
      ros_adapter::toGridMessage(grid, Eigen::Isometry3d::Identity(), frame, ros::Time::now(), Velocity{}, "oracle", msg);
      pub.publish(msg);
      ros::spinOnce();
      r.sleep();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("oracle_grid_node: %s", e.what());
    return 1;
  }
  return 0;
}
