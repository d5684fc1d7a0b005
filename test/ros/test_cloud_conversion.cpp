#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"

using namespace trav_costmap;
using sensor_msgs::PointField;

namespace {
SemanticCloud sample() {
  SemanticCloud c;
  for (int i = 0; i < 7; ++i) {
    SemanticPoint p;
    p.x = 0.5f * i;
    p.y = -0.25f * i;
    p.z = 0.1f * i;
    p.rgba = packedColor(i % 11);
    p.label = static_cast<std::uint32_t>(i % 11);
    c.push_back(p);
  }
  c[3].x = NAN;
  return c;
}

void addField(sensor_msgs::PointCloud2& m, const char* name, std::uint32_t offset, std::uint8_t type) {
  PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  m.fields.push_back(f);
}
}  // namespace

TEST(CloudConversion, RoundTrip) {
  const SemanticCloud in = sample();
  sensor_msgs::PointCloud2 msg;
  ros_adapter::toPointCloud2(in, msg);
  EXPECT_EQ(msg.width, in.size());
  const auto out = ros_adapter::fromPointCloud2(msg);
  EXPECT_TRUE(out.has_rgb);
  EXPECT_TRUE(out.has_label);
  ASSERT_EQ(out.cloud.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (i == 3) {
      EXPECT_TRUE(std::isnan(out.cloud[i].x));
      continue;
    }
    EXPECT_EQ(out.cloud[i].x, in[i].x);
    EXPECT_EQ(out.cloud[i].y, in[i].y);
    EXPECT_EQ(out.cloud[i].z, in[i].z);
    EXPECT_EQ(out.cloud[i].rgba & 0xffffffu, in[i].rgba & 0xffffffu);
    EXPECT_EQ(out.cloud[i].label, in[i].label);
  }
}

TEST(CloudConversion, DoubleCoordinatesAndSmallLabelsWithoutColour) {
  sensor_msgs::PointCloud2 msg;
  addField(msg, "x", 0, PointField::FLOAT64);
  addField(msg, "y", 8, PointField::FLOAT64);
  addField(msg, "z", 16, PointField::FLOAT64);
  addField(msg, "label", 24, PointField::UINT8);
  msg.point_step = 25;
  msg.width = 2;
  msg.height = 1;
  msg.row_step = 50;
  msg.data.resize(50);
  const double xyz[2][3] = {{1.5, -2.0, 0.25}, {3.0, 4.0, -1.0}};
  for (int i = 0; i < 2; ++i) {
    std::memcpy(msg.data.data() + 25 * i, xyz[i], 24);
    msg.data[25 * i + 24] = static_cast<std::uint8_t>(6 + i);
  }
  const auto out = ros_adapter::fromPointCloud2(msg);
  EXPECT_FALSE(out.has_rgb);
  EXPECT_TRUE(out.has_label);
  ASSERT_EQ(out.cloud.size(), 2u);
  EXPECT_FLOAT_EQ(out.cloud[1].y, 4.0f);
  EXPECT_EQ(out.cloud[0].label, 6u);
  EXPECT_EQ(out.cloud[1].label, 7u);
  EXPECT_EQ(out.cloud[1].rgba, 0u);
}

TEST(CloudConversion, MissingLabelFieldIsReported) {
  sensor_msgs::PointCloud2 msg;
  ros_adapter::toPointCloud2(sample(), msg);
  msg.fields.pop_back();  // drop "label"
  const auto out = ros_adapter::fromPointCloud2(msg);
  EXPECT_FALSE(out.has_label);
  for (const auto& p : out.cloud) EXPECT_EQ(p.label, 0u);
}

TEST(CloudConversion, BadLayoutsThrowNamingTheProblem) {
  auto message = [](const sensor_msgs::PointCloud2& m) {
    try {
      ros_adapter::fromPointCloud2(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  sensor_msgs::PointCloud2 good;
  ros_adapter::toPointCloud2(sample(), good);

  auto m = good;
  m.fields.erase(m.fields.begin() + 1);  // no y
  EXPECT_NE(message(m).find("'y'"), std::string::npos);
  m = good;
  m.data.resize(m.data.size() - 1);  // truncated buffer
  EXPECT_NE(message(m).find("data size"), std::string::npos);
  m = good;
  m.row_step = m.point_step;  // rows shorter than width points
  EXPECT_NE(message(m).find("row_step"), std::string::npos);
  m = good;
  m.fields[4].offset = 18;  // label would read past the point
  EXPECT_NE(message(m).find("label"), std::string::npos);
  m = good;
  m.fields[0].datatype = 42;
  EXPECT_NE(message(m).find("datatype"), std::string::npos);
  m = good;
  m.is_bigendian = true;
  EXPECT_NE(message(m).find("big-endian"), std::string::npos);
}

// A lidar driver's cloud: x, y, z, intensity, ring, and a label from a point-cloud segmenter; no rgb.
static sensor_msgs::PointCloud2 lidarCloud(const std::vector<std::uint16_t>& labels) {
  sensor_msgs::PointCloud2 msg;
  addField(msg, "x", 0, PointField::FLOAT32);
  addField(msg, "y", 4, PointField::FLOAT32);
  addField(msg, "z", 8, PointField::FLOAT32);
  addField(msg, "intensity", 12, PointField::FLOAT32);
  addField(msg, "ring", 16, PointField::UINT16);
  addField(msg, "label", 18, PointField::UINT16);
  msg.point_step = 20;
  msg.width = static_cast<std::uint32_t>(labels.size());
  msg.height = 1;
  msg.row_step = msg.point_step * msg.width;
  msg.data.assign(msg.row_step, 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const float xyzi[4] = {1.0f + i, -0.5f * i, 0.1f, 37.0f};
    std::memcpy(msg.data.data() + 20 * i, xyzi, 16);
    std::memcpy(msg.data.data() + 20 * i + 18, &labels[i], 2);
  }
  return msg;
}

TEST(CloudConversion, LidarCloudWithLabelButNoColourIsAccepted) {
  const auto out = ros_adapter::fromPointCloud2(lidarCloud({1, 6, 3}));
  EXPECT_FALSE(out.has_rgb);
  EXPECT_TRUE(out.has_label);
  ASSERT_EQ(out.cloud.size(), 3u);
  EXPECT_FLOAT_EQ(out.cloud[2].x, 3.0f);
  EXPECT_FLOAT_EQ(out.cloud[2].y, -1.0f);
  EXPECT_EQ(out.cloud[1].label, 6u);
  EXPECT_EQ(out.cloud[1].rgba, 0u);
}

TEST(CloudConversion, LabelMapRemapsExternalIdsAndCountsTheUnmapped) {
  // RELLIS-3D-style ids: 19 bush, 3 grass, 2 unused by the ontology.
  const LabelMap map = LabelMap::fromYamlText("map:\n  19: bush\n  3: low_grass\n");
  const auto out = ros_adapter::fromPointCloud2(lidarCloud({19, 3, 2, 19}), &map);
  EXPECT_EQ(out.unmapped_labels, 1u);
  EXPECT_EQ(out.cloud[0].label, semantic::kBush);
  EXPECT_EQ(out.cloud[1].label, semantic::kLowGrass);
  EXPECT_EQ(out.cloud[2].label, semantic::kUnknown);
  // Without a label field the map has nothing to act on.
  sensor_msgs::PointCloud2 no_label;
  ros_adapter::toPointCloud2(sample(), no_label);
  no_label.fields.pop_back();
  EXPECT_EQ(ros_adapter::fromPointCloud2(no_label, &map).unmapped_labels, 0u);
}
