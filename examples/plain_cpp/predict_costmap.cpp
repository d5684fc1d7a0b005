// Predicts a traversability costmap from one point cloud, with no ROS:
//   predict_costmap WEIGHTS.safetensors [OUT.png]
#include <cstdio>
#include <exception>

#include <trav_costmap/core/semantic_classes.hpp>
#include <trav_costmap/costmap/methods.hpp>
#include <trav_costmap/costmap/pipeline.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: predict_costmap WEIGHTS.safetensors [OUT.png]\n");
    return 1;
  }
  try {
    // 1. The pipeline: 10 m x 10 m grid at 0.1 m around the robot, the learned network.
    trav_costmap::MethodConfig method;
    method.method = "network";
    method.weights_path = argv[1];
    method.num_threads = 2;
    trav_costmap::CostmapPipeline pipeline(trav_costmap::PipelineConfig{}, trav_costmap::makeMethod(method));

    // 2. A cloud in the gravity-aligned robot frame (x forward, y left, z up): flat ground ahead and
    //    a tree trunk 2 m ahead.
    trav_costmap::SemanticCloud cloud;
    auto add = [&](float x, float y, float z, std::uint8_t cls) {
      trav_costmap::SemanticPoint p;
      p.x = x;
      p.y = y;
      p.z = z;
      p.label = cls;
      p.rgba = trav_costmap::packedColor(cls);
      cloud.push_back(p);
    };
    for (float x = 0.5f; x < 5.0f; x += 0.05f)
      for (float y = -2.5f; y < 2.5f; y += 0.05f) add(x, y, -0.13f, trav_costmap::semantic::kGround);
    for (float z = -0.13f; z < 1.5f; z += 0.02f) add(2.05f, 0.05f, z, trav_costmap::semantic::kTrunk);

    // 3. Predict at the robot's current velocity and read the grid.
    const trav_costmap::TraversabilityGrid& t = pipeline.update(cloud, {0.8, 0.0});
    int ix, iy;
    pipeline.grid().cellOf(2.05, 0.05, ix, iy);
    const bool trunk_lethal = t.state(t.index(ix, iy)) == trav_costmap::cost::CellState::kLethal;
    pipeline.grid().cellOf(3.5, -1.0, ix, iy);
    const float ground = t.value(t.index(ix, iy));
    std::printf("known cells %zu, lethal %zu, trunk lethal: %s, ground traversability %.3f, %s\n", t.numKnown(),
                t.numLethal(), trunk_lethal ? "yes" : "no", ground, pipeline.times().toJson().c_str());
    if (argc > 2) trav_costmap::writeTraversabilityPng(t, argv[2]);
    return trunk_lethal && ground >= 0.0f && ground <= 1.0f ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "predict_costmap: %s\n", e.what());
    return 2;
  }
}
