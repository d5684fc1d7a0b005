// RGB-D + labels -> semantic cloud (see semantic_cloud.hpp).
#include "trav_costmap/seg/semantic_cloud.hpp"

#include "trav_costmap/seg/segmenter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace trav_costmap::seg {

namespace {
std::string sizeOf(const cv::Mat& m) { return std::to_string(m.cols) + " x " + std::to_string(m.rows); }
}  // namespace

SemanticCloud semanticCloudFromImages(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& labels,
                                      const PinholeIntrinsics& k, const SemanticCloudOptions& o,
                                      SemanticCloudStats* stats) {
  const std::string where = "semanticCloudFromImages: ";
  if (depth.empty()) throw std::invalid_argument(where + "empty depth image");
  if (labels.empty()) throw std::invalid_argument(where + "empty label image");
  if (depth.type() != CV_32FC1 && depth.type() != CV_16UC1)
    throw std::invalid_argument(where + "depth must be CV_32FC1 [m] or CV_16UC1, got " + cv::typeToString(depth.type()));
  if (labels.type() != CV_8UC1) throw std::invalid_argument(where + "labels must be CV_8UC1, got " + cv::typeToString(labels.type()));
  if (labels.size() != depth.size())
    throw std::invalid_argument(where + "label image " + sizeOf(labels) + " and depth image " + sizeOf(depth) +
                                " differ in size (registered depth expected)");
  const bool camera_color = o.color == CloudColor::kCamera;
  if (camera_color && rgb.empty()) throw std::invalid_argument(where + "CloudColor::kCamera needs the colour image");
  if (!rgb.empty()) {
    if (rgb.type() != CV_8UC3) throw std::invalid_argument(where + "rgb must be CV_8UC3, got " + cv::typeToString(rgb.type()));
    if (rgb.size() != depth.size())
      throw std::invalid_argument(where + "colour image " + sizeOf(rgb) + " and depth image " + sizeOf(depth) +
                                  " differ in size (registered depth expected)");
  }
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0 && std::isfinite(k.cx) && std::isfinite(k.cy)))
    throw std::invalid_argument(where + "intrinsics need finite fx, fy > 0 and finite cx, cy (camera_info all zero?)");
  if (o.stride < 1) throw std::invalid_argument(where + "stride must be >= 1");
  if (!(o.min_depth >= 0 && o.max_depth > o.min_depth)) throw std::invalid_argument(where + "needs 0 <= min_depth < max_depth");
  if (depth.type() == CV_16UC1 && !(o.depth_scale > 0 && std::isfinite(o.depth_scale)))
    throw std::invalid_argument(where + "depth_scale must be positive");

  SemanticCloudStats st;
  SemanticCloud cloud;
  cloud.reserve(static_cast<std::size_t>(depth.rows / o.stride + 1) * static_cast<std::size_t>(depth.cols / o.stride + 1));
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy), scale16 = static_cast<float>(o.depth_scale);
  for (int v = 0; v < depth.rows; v += o.stride) {
    const std::uint8_t* lab = labels.ptr<std::uint8_t>(v);
    const std::uint8_t* col = rgb.empty() ? nullptr : rgb.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth.cols; u += o.stride) {
      ++st.pixels;
      const float z = depth.type() == CV_32FC1 ? depth.ptr<float>(v)[u] : depth.ptr<std::uint16_t>(v)[u] * scale16;
      if (!std::isfinite(z) || z <= 0.f) {
        ++st.invalid_depth;
        continue;
      }
      if (z < o.min_depth || z > o.max_depth) {
        ++st.out_of_range;
        continue;
      }
      std::uint8_t label = lab[u];
      if (!isValidClassId(label)) {
        label = semantic::kUnknown;
        ++st.unknown_label;
      } else if (o.drop_unknown && label == semantic::kUnknown) {
        ++st.unknown_label;
      }
      if (o.drop_unknown && label == semantic::kUnknown) continue;
      SemanticPoint p;
      p.x = (static_cast<float>(u) - cx) * ifx * z;
      p.y = (static_cast<float>(v) - cy) * ify * z;
      p.z = z;
      p.label = label;
      if (camera_color) {
        const std::uint8_t* c = col + 3 * u;
        p.rgba = 0xFF000000u | (std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) | std::uint32_t(c[2]);
      } else {
        p.rgba = 0xFF000000u | packedColor(label);
      }
      cloud.push_back(p);
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  if (stats) *stats = st;
  return cloud;
}

SemanticCloud segmentToCloud(Segmenter& segmenter, const cv::Mat& rgb, const cv::Mat& depth, const PinholeIntrinsics& k,
                             const SemanticCloudOptions& options, SemanticCloudStats* stats, cv::Mat* labels,
                             const ObstacleSpreadConfig& spread) {
  cv::Mat own;
  cv::Mat& l = labels ? *labels : own;
  segmenter.segment(rgb, l);
  spreadObstacleLabels(l, depth, k.fx, spread, options.depth_scale);
  return semanticCloudFromImages(rgb, depth, l, k, options, stats);
}

}  // namespace trav_costmap::seg
