#include "trav_costmap/core/grid_image.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {
namespace {

const cv::Vec3b kUnknownGrey(128, 128, 128);
constexpr int kTitleHeight = 28;

// Grid cell (ix, iy) → image pixel block, x up and y left as seen from above behind the robot.
template <typename F>
cv::Mat paint(const LocalGrid& grid, int ppc, F colorOf) {
  cv::Mat img(grid.cols() * ppc, grid.rows() * ppc, CV_8UC3);
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const cv::Vec3b c = grid.known(ix, iy) ? colorOf(grid.index(ix, iy)) : kUnknownGrey;
      const int row = (grid.cols() - 1 - ix) * ppc, col = (grid.rows() - 1 - iy) * ppc;
      img(cv::Rect(col, row, ppc, ppc)).setTo(c);
    }
  }
  return img;
}

cv::Mat scalarPanel(const LocalGrid& grid, GridLayer layer, double max_value, int ppc) {
  cv::Mat gray(1, 256, CV_8UC1), lut;
  for (int i = 0; i < 256; ++i) gray.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::applyColorMap(gray, lut, cv::COLORMAP_VIRIDIS);
  const float* v = grid.layer(layer);
  return paint(grid, ppc, [&](std::size_t i) {
    const double t = std::min(1.0, std::max(0.0, v[i] / max_value));
    return lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(t * 255)));
  });
}

cv::Mat titled(const cv::Mat& panel, const std::string& title) {
  cv::Mat out(panel.rows + kTitleHeight, panel.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  panel.copyTo(out(cv::Rect(0, kTitleHeight, panel.cols, panel.rows)));
  cv::putText(out, title, cv::Point(6, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return out;
}

void markRobot(cv::Mat& panel, const LocalGrid& grid, int ppc) {
  int ix, iy;
  if (!grid.cellOf(0.0, 0.0, ix, iy)) return;
  const cv::Point p((grid.rows() - 1 - iy) * ppc + ppc / 2, (grid.cols() - 1 - ix) * ppc + ppc / 2);
  cv::arrowedLine(panel, p + cv::Point(0, 3 * ppc), p - cv::Point(0, 3 * ppc), cv::Scalar(255, 255, 255),
                  2, cv::LINE_AA, 0, 0.4);
}

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

cv::Mat renderFeaturePanels(const LocalGrid& grid, const GridImageConfig& config) {
  const int ppc = std::max(1, config.pixels_per_cell);
  const float* sem = grid.layer(GridLayer::kSemantic);
  cv::Mat semantic = paint(grid, ppc, [&](std::size_t i) {
    const auto& c = semanticClass(static_cast<std::uint32_t>(sem[i]));
    return cv::Vec3b(c.b, c.g, c.r);
  });
  std::vector<cv::Mat> panels = {
      titled(semantic, "semantic class"),
      titled(scalarPanel(grid, GridLayer::kSlope, config.max_slope_deg, ppc),
             fmt("slope 0..%.0f deg", config.max_slope_deg)),
      titled(scalarPanel(grid, GridLayer::kFlatness, config.max_flatness, ppc),
             fmt("flatness 0..%.3f m", config.max_flatness)),
      titled(scalarPanel(grid, GridLayer::kHeightDiff, config.max_height_diff, ppc),
             fmt("height difference 0..%.2f m", config.max_height_diff)),
  };
  for (auto& p : panels) {
    cv::Mat body = p(cv::Rect(0, kTitleHeight, p.cols, p.rows - kTitleHeight));
    markRobot(body, grid, ppc);
  }
  // Legend of the classes under the panels.
  const int legend_h = 24;
  cv::Mat row;
  std::vector<cv::Mat> spaced;
  for (auto& p : panels) {
    spaced.push_back(p);
    spaced.emplace_back(p.rows, 8, CV_8UC3, cv::Scalar(255, 255, 255));
  }
  spaced.pop_back();
  cv::hconcat(spaced, row);
  cv::Mat out(row.rows + legend_h, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(out(cv::Rect(0, 0, row.cols, row.rows)));
  int x = 6;
  for (const auto& c : kSemanticClasses) {
    if (x + 110 > out.cols) break;
    cv::rectangle(out, cv::Rect(x, row.rows + 6, 12, 12), cv::Scalar(c.b, c.g, c.r), cv::FILLED);
    cv::putText(out, std::string(c.name), cv::Point(x + 16, row.rows + 17), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += 20 + static_cast<int>(c.name.size()) * 8;
  }
  return out;
}

void writePng(const cv::Mat& image, const std::string& path, const std::string& what) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(what + ": cannot write '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error(what + ": cannot write '" + path + "'");
}

void writeFeaturePng(const LocalGrid& grid, const std::string& path, const GridImageConfig& config) {
  writePng(renderFeaturePanels(grid, config), path, "writeFeaturePng");
}

}  // namespace trav_costmap
