// The layer inside a LayeredCostmap, driven directly (rostest provides the master): the contract a
// costmap_2d layer keeps with move_base. Each test names the defect it guards against.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include <costmap_2d/cost_values.h>
#include <costmap_2d/layered_costmap.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/ros/traversability_layer.hpp"

using namespace trav_costmap;

namespace {

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, const ros::Time& t,
                                          double x = 0.0) {
  geometry_msgs::TransformStamped ts;
  ts.header.stamp = t;
  ts.header.frame_id = parent;
  ts.child_frame_id = child;
  ts.transform.translation.x = x;
  ts.transform.rotation.w = 1.0;
  return ts;
}

/// Trail ahead of the robot (0.5–3 m), in base_link; `label` and `finite` make it bad on purpose.
sensor_msgs::PointCloud2 groundCloud(const ros::Time& t, std::uint32_t label = semantic::kTrail, bool finite = true) {
  SemanticCloud cloud;
  for (float x = 0.5f; x < 3.0f; x += 0.05f) {
    for (float y = -1.0f; y < 1.0f; y += 0.05f) {
      SemanticPoint p;
      p.x = finite ? x : std::numeric_limits<float>::quiet_NaN();
      p.y = finite ? y : std::numeric_limits<float>::infinity();
      p.z = -0.13f;
      p.label = label;
      p.rgba = packedColor(semantic::kTrail);
      cloud.push_back(p);
    }
  }
  sensor_msgs::PointCloud2 msg;
  ros_adapter::toPointCloud2(cloud, msg);
  msg.header.stamp = t;
  msg.header.frame_id = "base_link";
  return msg;
}

/// A 2 m × 2 m grid centred on (cx, 0) in odom, every cell t, one lethal cell at (lx, 0).
trav_costmap::TraversabilityMap gridMessage(const ros::Time& t, double cx, float value, double lethal_x = 1e9) {
  TraversabilityGrid g(GridGeometry::centered(2.0, 2.0, 0.1));
  for (std::size_t k = 0; k < g.numCells(); ++k) g.set(k, value);
  const int li = int(std::floor((lethal_x - cx + 1.0) / 0.1));
  if (li >= 0 && li < g.cols()) g.setLethal(g.index(li, 10));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().x() = cx;
  trav_costmap::TraversabilityMap msg;
  ros_adapter::toGridMessage(g, pose, "odom", t, Velocity{}, "test", msg);
  return msg;
}

/// A LayeredCostmap (odom, rolling or not) of 6 m × 6 m around the origin with one layer.
struct Harness {
  tf2_ros::Buffer tf;
  costmap_2d::LayeredCostmap layered;
  boost::shared_ptr<TraversabilityLayer> layer;
  std::string ns;

  Harness(const std::string& name, const std::function<void(ros::NodeHandle&)>& params, bool rolling = false)
      : layered("odom", rolling, true), ns(name) {
    tf.setUsingDedicatedThread(true);  // the test thread fills it, as a TransformListener would
    ros::NodeHandle nh("~/" + name);
    nh.setParam("method", "tns");
    nh.setParam("cloud_topic", "/" + name + "/points");
    nh.setParam("expected_update_rate", 0.0);
    params(nh);
    layered.resizeMap(60, 60, 0.1, -3.0, -3.0);
    std::vector<geometry_msgs::Point> fp(4);
    fp[0].x = 0.3, fp[0].y = 0.2, fp[1].x = 0.3, fp[1].y = -0.2, fp[2].x = -0.3, fp[2].y = -0.2, fp[3].x = -0.3,
    fp[3].y = 0.2;
    layered.setFootprint(fp);
    layer = boost::make_shared<TraversabilityLayer>();
    layered.addPlugin(layer);
    layer->initialize(&layered, name, &tf);
  }
  // No deactivate(): destruction itself must be safe (LayeredCostmap destroys the layer).

  void setTf(const ros::Time& t, double x = 0.0) { tf.setTransform(transform("odom", "base_link", t, x), "test"); }

  unsigned char layerCost(double x, double y) {
    unsigned mx, my;
    EXPECT_TRUE(layer->worldToMap(x, y, mx, my));
    return layer->getCost(mx, my);
  }
  unsigned char masterCost(double x, double y) {
    unsigned mx, my;
    EXPECT_TRUE(layered.getCostmap()->worldToMap(x, y, mx, my));
    return layered.getCostmap()->getCost(mx, my);
  }
};

/// The parameters of a layer whose one source is a TraversabilityMap on /<name>/grid.
std::function<void(ros::NodeHandle&)> gridSource(const std::string& name) {
  return [name](ros::NodeHandle& nh) {
    nh.setParam("observation_sources", "grid");
    nh.setParam("grid/topic", "/" + name + "/grid");
    nh.setParam("grid/data_type", "TraversabilityMap");
  };
}

template <typename Msg>
ros::Publisher advertiseAndWait(const std::string& topic) {
  ros::Publisher pub = ros::NodeHandle().advertise<Msg>(topic, 5);
  for (int i = 0; i < 50 && pub.getNumSubscribers() == 0; ++i) ros::Duration(0.1).sleep();
  EXPECT_GT(pub.getNumSubscribers(), 0u) << topic;
  return pub;
}

/// Publishes (with tf) until `done` holds after an update, or 5 s pass.
bool feedUntil(Harness& h, ros::Publisher& pub, const std::function<sensor_msgs::PointCloud2(ros::Time)>& make,
               const std::function<bool()>& done, double robot_x = 0.0) {
  for (int i = 0; i < 50; ++i) {
    const ros::Time now = ros::Time::now();
    h.setTf(now, robot_x);
    pub.publish(make(now));
    ros::Duration(0.1).sleep();
    h.layered.updateMap(robot_x, 0.0, 0.0);
    if (done()) return true;
  }
  return false;
}

/// Sets one parameter of a layer through its dynamic_reconfigure service.
bool reconfigure(const std::string& layer, const std::string& name, double value, bool is_bool) {
  dynamic_reconfigure::Reconfigure srv;
  if (is_bool) {
    dynamic_reconfigure::BoolParameter p;
    p.name = name;
    p.value = value != 0.0;
    srv.request.config.bools.push_back(p);
  } else {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  return ros::service::call(ros::this_node::getName() + "/" + layer + "/set_parameters", srv);
}

/// Sets one integer parameter of a layer through its dynamic_reconfigure service.
bool reconfigureInt(const std::string& layer, const std::string& name, int value) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::IntParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.ints.push_back(p);
  return ros::service::call(ros::this_node::getName() + "/" + layer + "/set_parameters", srv);
}

}  // namespace

// Defect: a broken layer (bad weights) reported itself current, and move_base drove on nothing.
TEST(LayerLifecycle, BrokenLayerIsNotCurrentUnlessAskedTo) {
  Harness broken("broken", [](ros::NodeHandle& nh) {
    nh.setParam("method", "network");
    nh.setParam("weights_path", "/nonexistent/costnet.safetensors");
  });
  EXPECT_FALSE(broken.layer->usable());
  broken.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(broken.layer->isCurrent());
  EXPECT_FALSE(broken.layered.isCurrent());
  Harness opt_in("broken_opt_in", [](ros::NodeHandle& nh) {
    nh.setParam("method", "network");
    nh.setParam("weights_path", "/nonexistent/costnet.safetensors");
    nh.setParam("broken_is_current", true);
  });
  opt_in.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_TRUE(opt_in.layer->isCurrent());
}

// costmap_2d initialises plugins before it sizes the master (0 x 0 cells), as move_base's global
// costmap does: the layer must survive that (it once threw and took move_base down) and work once sized.
TEST(LayerLifecycle, InitialisedBeforeTheCostmapIsSized) {
  tf2_ros::Buffer tf;
  tf.setUsingDedicatedThread(true);
  costmap_2d::LayeredCostmap layered("odom", false, true);
  ros::NodeHandle nh("~/unsized");
  nh.setParam("method", "tns");
  nh.setParam("cloud_topic", "/unsized/points");
  auto layer = boost::make_shared<TraversabilityLayer>();
  layered.addPlugin(layer);
  ASSERT_NO_THROW(layer->initialize(&layered, "unsized", &tf));
  EXPECT_TRUE(layer->usable());
  ASSERT_NO_THROW(layered.updateMap(0.0, 0.0, 0.0));
  layered.resizeMap(60, 60, 0.1, -3.0, -3.0);
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/unsized/points");
  bool placed = false;
  for (int i = 0; i < 50 && !placed; ++i) {
    const ros::Time now = ros::Time::now();
    tf.setTransform(transform("odom", "base_link", now), "test");
    pub.publish(groundCloud(now));
    ros::Duration(0.1).sleep();
    layered.updateMap(0.0, 0.0, 0.0);
    unsigned mx, my;
    placed = layer->worldToMap(1.5, 0.0, mx, my) && layer->getCost(mx, my) != costmap_2d::NO_INFORMATION;
  }
  EXPECT_TRUE(placed);
}

// Defect: staleness used the message stamp; costmap_2d's expected_update_rate uses receipt time.
// Also: the layer was current before any frame arrived.
TEST(LayerLifecycle, CurrentByReceiptTimeStaleWithoutInputAndReset) {
  Harness h("receipt", [](ros::NodeHandle& nh) { nh.setParam("expected_update_rate", 0.5); });
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(h.layer->isCurrent()) << "current before any frame";
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/receipt/points");
  // Clouds stamped 5 s in the past (a slow driver), received now: fresh.
  const bool placed = feedUntil(
      h, pub,
      [&](ros::Time now) {
        const ros::Time old = now - ros::Duration(5.0);
        h.setTf(old);
        return groundCloud(old);
      },
      [&] { return h.layerCost(1.5, 0.0) != costmap_2d::NO_INFORMATION; });
  ASSERT_TRUE(placed) << "the layer never wrote the observed cells";
  EXPECT_TRUE(h.layer->isCurrent());
  EXPECT_LT(h.masterCost(1.5, 0.0), costmap_2d::INSCRIBED_INFLATED_OBSTACLE);  // the trail
  EXPECT_EQ(h.layerCost(-2.0, 0.0), costmap_2d::NO_INFORMATION);               // behind: never seen
  ros::Duration(0.8).sleep();
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(h.layer->isCurrent()) << "no cloud for longer than expected_update_rate";
  h.layer->reset();
  EXPECT_EQ(h.layerCost(1.5, 0.0), costmap_2d::NO_INFORMATION);
  // The stored frames are gone too, not only the layer's rendered costs: a later update would
  // render them again.
  EXPECT_EQ(h.layer->worldCostmap().numKnown(), 0u) << "reset() kept the stored traversability";
  h.layer->addExtraBounds(-3.0, -3.0, 3.0, 3.0);  // the whole window, as a clear-costmap recovery asks
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.layerCost(1.5, 0.0), costmap_2d::NO_INFORMATION) << "a frame from before reset() came back";
}

// Defect: an all-NaN cloud (or one whose labels are all unknown) counted as a fresh frame.
TEST(LayerLifecycle, CloudsWithoutUsablePointsDoNotRefresh) {
  Harness h("nan", [](ros::NodeHandle& nh) { nh.setParam("expected_update_rate", 0.6); });
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/nan/points");
  ASSERT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); }, [&] { return h.layer->isCurrent(); }));
  const auto before = h.layer->inputCounts();
  // 1.5 s of bad clouds: half NaN-only, half unlabelled.
  int n = 0;
  const bool went_stale = feedUntil(
      h, pub, [&](ros::Time t) { return ++n % 2 ? groundCloud(t, semantic::kTrail, false) : groundCloud(t, 0); },
      [&] { return !h.layer->isCurrent(); });
  EXPECT_TRUE(went_stale) << "bad clouds kept the layer current";
  const auto after = h.layer->inputCounts();
  EXPECT_GT(after.count(CloudOutcome::kNoFinitePoints), before.count(CloudOutcome::kNoFinitePoints));
  EXPECT_GT(after.count(CloudOutcome::kUnlabelled), before.count(CloudOutcome::kUnlabelled));
  EXPECT_EQ(after.count(CloudOutcome::kPredicted), before.count(CloudOutcome::kPredicted));
  // Good clouds again: current again.
  EXPECT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); }, [&] { return h.layer->isCurrent(); }));
}

// Defect: overwrite was the default and erased the layers below; 99 did not exist; an unknown
// integer silently meant overwrite.
TEST(LayerLifecycle, CombinationDefaultsToMaximumAndRejectsUnknownValues) {
  for (const auto& [value, expect_kept] : std::vector<std::pair<int, bool>>{{-1, true}, {0, false}, {99, true}}) {
    const std::string name = "combination_" + std::to_string(value + 1);
    Harness h(name, [value = value](ros::NodeHandle& nh) {
      if (value >= 0) nh.setParam("combination_method", value);
    });
    ASSERT_TRUE(h.layer->usable());
    ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/" + name + "/points");
    ASSERT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); },
                          [&] { return h.layerCost(1.5, 0.0) != costmap_2d::NO_INFORMATION; }));
    // A layer below has marked the cell 200 (a lidar obstacle layer, say).
    costmap_2d::Costmap2D master(60, 60, 0.1, -3.0, -3.0, 200);
    h.layer->updateCosts(master, 0, 0, 60, 60);
    unsigned mx, my;
    master.worldToMap(1.5, 0.0, mx, my);
    if (expect_kept) {
      EXPECT_EQ(master.getCost(mx, my), 200) << "combination " << value;
    } else {
      EXPECT_LT(master.getCost(mx, my), 200) << "combination " << value;
    }
    master.worldToMap(-2.0, 0.0, mx, my);
    EXPECT_EQ(master.getCost(mx, my), 200) << "unknown cells are never written";
  }
  Harness bad("combination_bad", [](ros::NodeHandle& nh) { nh.setParam("combination_method", 2); });
  EXPECT_FALSE(bad.layer->usable());
  bad.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(bad.layer->isCurrent());
  Harness by_name("combination_name", [](ros::NodeHandle& nh) { nh.setParam("combination_method", "overwrite"); });
  EXPECT_TRUE(by_name.layer->usable());
  int stored = -1;
  ros::NodeHandle("~/combination_name").getParam("combination_method", stored);
  EXPECT_EQ(stored, 0);
}

// Defect: clear-costmap recovery had no effect (the extra bounds were never used).
TEST(LayerLifecycle, ClearCostmapRecoveryClearsTheLayerAndTheMaster) {
  Harness h("clearing", [](ros::NodeHandle& nh) { nh.setParam("footprint_clearing_enabled", false); });
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/clearing/points");
  ASSERT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); },
                        [&] { return h.masterCost(2.5, 0.0) != costmap_2d::NO_INFORMATION; }));
  pub.shutdown();
  ros::Duration(0.3).sleep();
  h.layered.updateMap(0.0, 0.0, 0.0);
  // What ClearCostmapRecovery::clearMap does with reset_distance 2 m around the robot.
  int sx, sy, ex, ey;
  h.layer->worldToMapNoBounds(-1.0, -1.0, sx, sy);
  h.layer->worldToMapNoBounds(1.0, 1.0, ex, ey);
  {
    std::lock_guard<costmap_2d::Costmap2D::mutex_t> lock(*h.layer->getMutex());
    h.layer->clearArea(sx, sy, ex, ey, false);
    h.layer->addExtraBounds(-3.0, -3.0, 3.0, 3.0);
  }
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.layerCost(2.5, 0.0), costmap_2d::NO_INFORMATION);
  EXPECT_EQ(h.masterCost(2.5, 0.0), costmap_2d::NO_INFORMATION) << "the master kept the cleared cells";
  EXPECT_NE(h.layerCost(0.7, 0.0), costmap_2d::NO_INFORMATION) << "inside reset_distance is kept";
}

// Defect: no footprint clearing. Grid input (data_type TraversabilityMap) places a frame without
// the network; a lethal cell under the robot is freed, one ahead of it is kept.
TEST(LayerLifecycle, FootprintClearingAndGridInput) {
  Harness h("footprint", gridSource("footprint"));
  ASSERT_TRUE(h.layer->usable());
  ros::Publisher pub = advertiseAndWait<trav_costmap::TraversabilityMap>("/footprint/grid");
  bool seen = false;
  for (int i = 0; i < 50 && !seen; ++i) {
    const ros::Time now = ros::Time::now();
    pub.publish(gridMessage(now, 1.0, 0.4f, /*lethal_x=*/0.05));
    pub.publish(gridMessage(now, 1.0, 0.4f, /*lethal_x=*/1.55));
    ros::Duration(0.1).sleep();
    h.layered.updateMap(0.0, 0.0, 0.0);
    seen = h.layerCost(1.0, 0.5) != costmap_2d::NO_INFORMATION;
  }
  ASSERT_TRUE(seen) << "the grid source never placed a frame";
  EXPECT_EQ(h.layerCost(1.0, 0.5), cost::toCostmapCost(cost::CellState::kTraversable, 0.4f));
  EXPECT_EQ(h.layerCost(1.55, 0.05), costmap_2d::LETHAL_OBSTACLE);  // ahead of the robot
  pub.publish(gridMessage(ros::Time::now(), 1.0, 0.4f, 0.05));
  ros::Duration(0.3).sleep();
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.layerCost(0.05, 0.05), costmap_2d::FREE_SPACE) << "a lethal cell under the footprint";
  EXPECT_EQ(h.layerCost(-0.25, -0.15), costmap_2d::FREE_SPACE) << "an unseen cell under the footprint";
  // Defect: a lethal_threshold change applied to new frames only. Above t = 0.4: lethal at once.
  ASSERT_TRUE(reconfigure("footprint", "lethal_threshold", 0.5, false));
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.masterCost(1.0, 0.5), costmap_2d::LETHAL_OBSTACLE);
  // Under the robot the same t = 0.4 is freed: a lethal cell there makes the local planner reject
  // every trajectory.
  EXPECT_EQ(h.masterCost(0.15, 0.05), costmap_2d::FREE_SPACE) << "the threshold made a cell under the robot lethal";
  ASSERT_TRUE(reconfigure("footprint", "lethal_threshold", 0.0, false));
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.masterCost(1.0, 0.5), cost::toCostmapCost(cost::CellState::kTraversable, 0.4f));
}

// Several sources: the layer is current only while every source delivers.
TEST(LayerLifecycle, SeveralObservationSources) {
  Harness h("multi", [](ros::NodeHandle& nh) {
    nh.setParam("observation_sources", "front grid");
    nh.setParam("front/topic", "/multi/front");
    nh.setParam("front/expected_update_rate", 0.5);
    nh.setParam("grid/topic", "/multi/grid");
    nh.setParam("grid/data_type", "TraversabilityMap");
    nh.setParam("grid/expected_update_rate", 0.5);
  });
  ASSERT_TRUE(h.layer->usable());
  ros::Publisher clouds = advertiseAndWait<sensor_msgs::PointCloud2>("/multi/front");
  ros::Publisher grids = advertiseAndWait<trav_costmap::TraversabilityMap>("/multi/grid");
  auto both = [&](bool send_grid) {
    const ros::Time now = ros::Time::now();
    h.setTf(now);
    clouds.publish(groundCloud(now));
    if (send_grid) grids.publish(gridMessage(now, -2.0, 0.9f));
    ros::Duration(0.1).sleep();
    h.layered.updateMap(0.0, 0.0, 0.0);
  };
  for (int i = 0; i < 50 && !h.layer->isCurrent(); ++i) both(true);
  ASSERT_TRUE(h.layer->isCurrent());
  EXPECT_NE(h.layerCost(1.5, 0.0), costmap_2d::NO_INFORMATION);   // from the cloud
  EXPECT_EQ(h.layerCost(-2.0, 0.0), cost::toCostmapCost(cost::CellState::kTraversable, 0.9f));  // from the grid
  for (int i = 0; i < 10; ++i) both(false);  // 1 s without the grid
  EXPECT_FALSE(h.layer->isCurrent()) << "a silent source must make the layer stale";
}

// Defects: disabling through dynamic_reconfigure left inference running; deactivate must stop it.
// (Threshold changes: FootprintClearingAndGridInput; combination changes: the next test.)
TEST(LayerLifecycle, DisableAndDeactivate) {
  Harness h("toggle", [](ros::NodeHandle&) {});
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/toggle/points");
  ASSERT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); },
                        [&] { return h.layerCost(1.5, 0.0) != costmap_2d::NO_INFORMATION; }));
  // Disabled: clouds are not predicted.
  ASSERT_TRUE(reconfigure("toggle", "enabled", 0.0, true));
  const auto before = h.layer->inputCounts();
  for (int i = 0; i < 5; ++i) {
    pub.publish(groundCloud(ros::Time::now()));
    ros::Duration(0.1).sleep();
  }
  auto after = h.layer->inputCounts();
  EXPECT_EQ(after.count(CloudOutcome::kPredicted), before.count(CloudOutcome::kPredicted));
  EXPECT_GT(after.disabled, before.disabled);
  ASSERT_TRUE(reconfigure("toggle", "enabled", 1.0, true));
  // Deactivated: not even received.
  h.layer->deactivate();
  const auto deactivated = h.layer->inputCounts();
  for (int i = 0; i < 5; ++i) {
    pub.publish(groundCloud(ros::Time::now()));
    ros::Duration(0.1).sleep();
  }
  after = h.layer->inputCounts();
  EXPECT_EQ(after.received, deactivated.received);
  EXPECT_EQ(after.disabled, deactivated.disabled);
  h.layer->activate();
  EXPECT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); }, [&] {
    return h.layer->inputCounts().count(CloudOutcome::kPredicted) >
           deactivated.count(CloudOutcome::kPredicted);
  }));
}

// Defect: a combination_method change through dynamic_reconfigure applied only where the layer
// next updated (the footprint), so the rest of the master kept the old combination's costs.
TEST(LayerLifecycle, ACombinationChangeRedrawsTheWholeLayer) {
  Harness h("recombine", gridSource("recombine"));
  ASSERT_TRUE(h.layer->usable());
  ros::Publisher pub = advertiseAndWait<trav_costmap::TraversabilityMap>("/recombine/grid");
  const unsigned char rough = cost::toCostmapCost(cost::CellState::kTraversable, 0.4f);
  bool seen = false;
  for (int i = 0; i < 50 && !seen; ++i) {
    pub.publish(gridMessage(ros::Time::now(), 1.0, 0.4f));
    ros::Duration(0.1).sleep();
    h.layered.updateMap(0.0, 0.0, 0.0);
    seen = h.masterCost(1.5, 0.5) == rough;
  }
  ASSERT_TRUE(seen) << "the grid was never placed";
  pub.shutdown();  // from now on the layer's own updates touch only the footprint
  ros::Duration(0.2).sleep();
  h.layered.updateMap(0.0, 0.0, 0.0);
  ASSERT_TRUE(reconfigureInt("recombine", "combination_method", 99));  // nothing
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.masterCost(1.5, 0.5), costmap_2d::NO_INFORMATION) << "the master kept the layer's cost";
  ASSERT_TRUE(reconfigureInt("recombine", "combination_method", 1));  // maximum again
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(h.masterCost(1.5, 0.5), rough) << "the layer's cost did not come back";
}

// Defect: a weights file whose patch size does not fit the grid was found frame by frame only, so
// the layer never became current and said so once per frame. It is refused at start-up instead.
TEST(LayerLifecycle, WeightsOfAnotherPatchSizeAreRefusedAtStartUp) {
  Harness h("patch_mismatch", [](ros::NodeHandle& nh) {
    nh.setParam("method", "network");
    nh.setParam("patch_size", 0.8);  // 8-cell patches; the shipped weights take 10
  });
  EXPECT_FALSE(h.layer->usable());
  h.layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(h.layer->isCurrent());
}

// Defect: reset() did not drop a frame that was being predicted, so it reappeared after the reset.
TEST(LayerLifecycle, ResetDropsTheFrameInFlight) {
  Harness h("reset", [](ros::NodeHandle& nh) { nh.setParam("method", "network"); });  // ~50–200 ms a frame
  ASSERT_TRUE(h.layer->usable());
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/reset/points");
  int dropped_in_flight = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    h.layer->reset();
    const auto before = h.layer->inputCounts();
    const ros::Time now = ros::Time::now();
    h.setTf(now);
    pub.publish(groundCloud(now));
    // Wait until the cloud was received, then reset while the worker predicts it.
    for (int i = 0; i < 500 && h.layer->inputCounts().received == before.received; ++i) ros::Duration(0.001).sleep();
    ros::Duration(0.005).sleep();
    h.layer->reset();
    const bool finished_before_reset =
        h.layer->inputCounts().count(CloudOutcome::kPredicted) > before.count(CloudOutcome::kPredicted);
    for (int i = 0; i < 200 && h.layer->inputCounts().count(CloudOutcome::kPredicted) ==
                                   before.count(CloudOutcome::kPredicted);
         ++i)
      ros::Duration(0.01).sleep();
    const bool finished_after_reset =
        !finished_before_reset &&
        h.layer->inputCounts().count(CloudOutcome::kPredicted) > before.count(CloudOutcome::kPredicted);
    h.layered.updateMap(0.0, 0.0, 0.0);
    if (finished_after_reset) {
      ++dropped_in_flight;
      // Footprint clearing writes the cells under the robot; nothing else may be known.
      EXPECT_LT(h.layer->worldCostmap().numKnown(), 100u) << "a frame predicted across reset() was placed";
    }
  }
  EXPECT_GT(dropped_in_flight, 0) << "no reset ever hit a frame in flight: the test did not test";
}

// Defect: the destructor let a subscriber callback run while the mutex it locks was destroyed.
TEST(LayerLifecycle, DestructionWithCallbacksInFlight) {
  std::atomic<bool> run{true};
  ros::Publisher pub = ros::NodeHandle().advertise<sensor_msgs::PointCloud2>("/destroy/points", 5);
  std::thread spam([&] {
    while (run) {
      pub.publish(groundCloud(ros::Time::now()));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  int destroyed_while_receiving = 0;
  for (int i = 0; i < 10; ++i) {
    {
      Harness h("destroy", [](ros::NodeHandle&) {});
      for (int k = 0; k < 50 && h.layer->inputCounts().received < 3; ++k) ros::Duration(0.02).sleep();
      // Clouds are still arriving at the moment of destruction, so callbacks are in flight.
      const auto before = h.layer->inputCounts().received;
      ros::Duration(0.02).sleep();
      if (h.layer->inputCounts().received > before) ++destroyed_while_receiving;
    }  // the Harness destroys its layer here, while clouds keep arriving
    // The destroyed layer no longer subscribes (a callback into it would touch freed memory).
    for (int k = 0; k < 50 && pub.getNumSubscribers() > 0; ++k) ros::Duration(0.01).sleep();
    EXPECT_EQ(pub.getNumSubscribers(), 0u) << "a destroyed layer still subscribes";
  }
  EXPECT_GE(destroyed_while_receiving, 5) << "clouds had stopped arriving before the layers were destroyed: "
                                             "the test did not test destruction with callbacks in flight";
  run = false;
  spam.join();
}

// Clouds, grids, resets, reconfiguration and costmap updates all at once (the ThreadSanitizer build
// checks this test for races; here it must end working and consistent).
TEST(LayerLifecycle, ConcurrentInputResetsAndReconfiguration) {
  Harness h("concurrent", [](ros::NodeHandle& nh) {
    nh.setParam("observation_sources", "cloud grid");
    nh.setParam("cloud/topic", "/concurrent/points");
    nh.setParam("grid/topic", "/concurrent/grid");
    nh.setParam("grid/data_type", "TraversabilityMap");
  });
  ASSERT_TRUE(h.layer->usable());
  ros::Publisher clouds = advertiseAndWait<sensor_msgs::PointCloud2>("/concurrent/points");
  ros::Publisher grids = advertiseAndWait<trav_costmap::TraversabilityMap>("/concurrent/grid");
  std::atomic<bool> run{true};
  std::thread input([&] {
    for (int i = 0; run; ++i) {
      const ros::Time now = ros::Time::now();
      h.setTf(now);
      clouds.publish(groundCloud(now, i % 5 ? semantic::kTrail : 0u));
      grids.publish(gridMessage(now, -1.5, 0.5f));
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
    }
  });
  std::thread resets([&] {
    for (int i = 0; run; ++i) {
      if (i % 3 == 0) h.layer->reset();
      reconfigure("concurrent", "lethal_threshold", (i % 4) * 0.1, false);
      reconfigure("concurrent", "enabled", i % 5 != 0, true);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  for (int i = 0; i < 150; ++i) {
    h.layered.updateMap(0.02 * (i % 10), 0.0, 0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  run = false;
  input.join();
  resets.join();
  ASSERT_TRUE(reconfigure("concurrent", "enabled", 1.0, true));
  ASSERT_TRUE(reconfigure("concurrent", "lethal_threshold", 0.0, false));
  const auto counts = h.layer->inputCounts();
  EXPECT_GT(counts.count(CloudOutcome::kPredicted), 0u);
  EXPECT_GT(counts.count(CloudOutcome::kUnlabelled), 0u);
  // Still working: a grid after all that is placed where it belongs.
  bool placed = false;
  for (int i = 0; i < 50 && !placed; ++i) {
    grids.publish(gridMessage(ros::Time::now(), -1.5, 0.5f));
    ros::Duration(0.1).sleep();
    h.layered.updateMap(0.0, 0.0, 0.0);
    placed = h.layerCost(-1.5, 0.5) == cost::toCostmapCost(cost::CellState::kTraversable, 0.5f);
  }
  EXPECT_TRUE(placed);
}

// The rolling window follows the robot and keeps what it saw at its world place.
TEST(LayerLifecycle, RollingWindowKeepsCellsInPlace) {
  Harness h("rolling", [](ros::NodeHandle& nh) { nh.setParam("footprint_clearing_enabled", false); }, true);
  ros::Publisher pub = advertiseAndWait<sensor_msgs::PointCloud2>("/rolling/points");
  ASSERT_TRUE(feedUntil(h, pub, [](ros::Time t) { return groundCloud(t); },
                        [&] { return h.layerCost(2.5, 0.0) != costmap_2d::NO_INFORMATION; }));
  const unsigned char c = h.layerCost(2.5, 0.0);
  pub.shutdown();
  ros::Duration(0.3).sleep();
  h.layered.updateMap(0.0, 0.0, 0.0);
  h.layered.updateMap(1.0, 0.3, 0.0);  // the robot moved 1 m ahead and 0.3 m left
  EXPECT_EQ(h.layerCost(2.5, 0.0), c);
  EXPECT_EQ(h.masterCost(2.5, 0.0), c);
  EXPECT_EQ(h.layerCost(3.9, 0.3), costmap_2d::NO_INFORMATION);  // new to the window
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_layer_lifecycle");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
