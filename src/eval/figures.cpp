#include "trav_costmap/eval/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap::eval {
namespace {
const cv::Scalar kBlack(0, 0, 0), kGrey(150, 150, 150), kWhite(255, 255, 255), kPurple(200, 40, 160);

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.5, cv::Scalar colour = kBlack) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}
}  // namespace

cv::Scalar methodColour(const std::string& m) {
  if (m == "ours") return {30, 30, 220};
  if (m == "tns") return {0, 150, 255};
  if (m == "hdif") return {220, 120, 30};
  return {120, 120, 120};
}

cv::Mat plotRoc(const std::vector<std::pair<std::string, CostmapScores>>& curves, const std::string& title) {
  const int W = 520, H = 520, L = 70, B = 60, S = 400;  // plot square S at (L, H − B − S)
  cv::Mat img(H, W, CV_8UC3, kWhite);
  auto px = [&](double fpr, double tpr) { return cv::Point(L + int(fpr * S + 0.5), H - B - int(tpr * S + 0.5)); };
  for (int k = 0; k <= 10; ++k) {
    const double v = k / 10.0;
    cv::line(img, px(v, 0), px(v, 1), cv::Scalar(230, 230, 230));
    cv::line(img, px(0, v), px(1, v), cv::Scalar(230, 230, 230));
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    if (k % 2 == 0) {
      text(img, buf, px(v, 0) + cv::Point(-12, 20), 0.4);
      text(img, buf, px(0, v) + cv::Point(-32, 5), 0.4);
    }
  }
  cv::rectangle(img, px(0, 1), px(1, 0), kBlack);
  cv::line(img, px(0, 0), px(1, 1), kGrey, 1, cv::LINE_AA);
  text(img, "false positive rate (obstacle called traversable)", cv::Point(L + 10, H - 18), 0.45);
  cv::Mat ylabel(20, S, CV_8UC3, kWhite);
  text(ylabel, "true positive rate (traversable called traversable)", cv::Point(5, 15), 0.42);
  cv::rotate(ylabel, ylabel, cv::ROTATE_90_COUNTERCLOCKWISE);
  ylabel.copyTo(img(cv::Rect(8, H - B - S, 20, S)));
  text(img, title, cv::Point(L, 30), 0.6);
  int row = 0;
  for (const auto& [name, s] : curves) {
    std::vector<cv::Point> pts;
    for (const RocPoint& p : s.roc) pts.push_back(px(p.false_positive_rate, p.true_positive_rate));
    cv::polylines(img, pts, false, methodColour(name), 2, cv::LINE_AA);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s (AUC %.3f)", name.c_str(), s.auc);
    const cv::Point at = px(0.45, 0.25) + cv::Point(0, 22 * row++);
    cv::line(img, at + cv::Point(0, -5), at + cv::Point(25, -5), methodColour(name), 3);
    text(img, buf, at + cv::Point(32, 0), 0.5);
  }
  return img;
}

cv::Mat plotTrajectories(const sim::GroundTruthGrid& gt, const std::vector<Trial>& trials,
                         const std::vector<TrajectorySet>& sets, const std::string& title) {
  const int scale = 1;  // one pixel per 0.1 m cell
  cv::Mat map(gt.rows * scale, gt.cols * scale, CV_8UC3);
  for (int r = 0; r < gt.rows; ++r) {
    for (int c = 0; c < gt.cols; ++c) {
      const auto& cls = kSemanticClasses[gt.label[std::size_t(r) * gt.cols + c]];
      // Pale colours so the trajectories stand out; obstacles stay dark.
      const double k = isImpassable(cls.id) ? 0.8 : 0.45;
      const cv::Vec3b col(std::uint8_t(255 - k * (255 - cls.b)), std::uint8_t(255 - k * (255 - cls.g)),
                          std::uint8_t(255 - k * (255 - cls.r)));
      map.at<cv::Vec3b>(gt.rows - 1 - r, c) = col;  // north up
    }
  }
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(int((p.x() - gt.x0) / gt.resolution * scale), int(gt.rows * scale - (p.y() - gt.y0) / gt.resolution * scale));
  };
  for (const TrajectorySet& set : sets) {
    for (std::size_t i = 0; i < set.paths.size(); ++i) {
      std::vector<cv::Point> pts;
      for (const auto& p : set.paths[i]) pts.push_back(px(p));
      cv::polylines(map, pts, false, methodColour(set.method), 2, cv::LINE_AA);
      if (!set.success[i] && !pts.empty()) cv::drawMarker(map, pts.back(), methodColour(set.method), cv::MARKER_TILTED_CROSS, 14, 2);
    }
  }
  for (std::size_t i = 0; i < trials.size(); ++i) {
    cv::circle(map, px(trials[i].start), 6, kPurple, 2, cv::LINE_AA);
    cv::circle(map, px(trials[i].goal), 6, kPurple, -1, cv::LINE_AA);
    text(map, std::to_string(i + 1), px(trials[i].start) + cv::Point(8, -6), 0.45, kPurple);
  }
  cv::Mat img(map.rows + 70, map.cols, CV_8UC3, kWhite);
  map.copyTo(img(cv::Rect(0, 40, map.cols, map.rows)));
  text(img, title, cv::Point(8, 26), 0.6);
  int x = 8;
  for (const TrajectorySet& set : sets) {
    cv::line(img, cv::Point(x, img.rows - 15), cv::Point(x + 25, img.rows - 15), methodColour(set.method), 3);
    text(img, set.method, cv::Point(x + 30, img.rows - 10));
    x += 110;
  }
  text(img, "o start  * goal  x failure", cv::Point(x + 10, img.rows - 10), 0.45, kPurple);
  return img;
}

cv::Mat sideBySide(const cv::Mat& camera, const std::vector<cv::Mat>& costmaps, const std::string& caption) {
  const int h = 300;
  std::vector<cv::Mat> tiles;
  auto add = [&](const cv::Mat& m) {
    if (m.empty()) return;
    cv::Mat t;
    cv::resize(m, t, cv::Size(int(double(m.cols) * h / m.rows), h), 0, 0, cv::INTER_AREA);
    if (t.channels() == 4) cv::cvtColor(t, t, cv::COLOR_BGRA2BGR);
    tiles.push_back(t);
    tiles.push_back(cv::Mat(h, 8, CV_8UC3, kWhite));
  };
  add(camera);
  for (const cv::Mat& m : costmaps) add(m);
  if (tiles.empty()) return cv::Mat(40, 400, CV_8UC3, kWhite);
  cv::Mat row;
  cv::hconcat(tiles, row);
  cv::Mat img(row.rows + 36, row.cols, CV_8UC3, kWhite);
  row.copyTo(img(cv::Rect(0, 36, row.cols, row.rows)));
  text(img, caption, cv::Point(8, 24), 0.55);
  return img;
}

cv::Mat plotFailure(const CostmapWindow& window, const sim::GroundTruthGrid& gt, const std::vector<Eigen::Vector2d>& path,
                    const Trial& trial, const std::string& caption) {
  const WorldGrid& w = window.grid;
  const int scale = std::max(1, 360 / std::max({w.cols, w.rows, 1}));
  cv::Mat map(w.rows * scale, w.cols * scale, CV_8UC3);
  const cv::Vec3b grey(150, 150, 150), magenta(255, 0, 255);
  for (int r = 0; r < w.rows; ++r) {
    for (int c = 0; c < w.cols; ++c) {
      const std::size_t k = std::size_t(r) * w.cols + c;
      cv::Vec3b col = window.lethal[k] ? kLethalBgr : std::isnan(window.t[k]) ? grey : rainbowColor(window.t[k]);
      const Eigen::Vector2d centre = w.centre(c, r);
      const int gc = int(std::floor((centre.x() - gt.x0) / gt.resolution));
      const int gr = int(std::floor((centre.y() - gt.y0) / gt.resolution));
      const bool inside = gc >= 0 && gr >= 0 && gc < gt.cols && gr < gt.rows;
      if (inside && !gt.traversable[std::size_t(gr) * gt.cols + gc] && !window.lethal[k]) col = magenta;
      map(cv::Rect(c * scale, (w.rows - 1 - r) * scale, scale, scale)).setTo(cv::Scalar(col[0], col[1], col[2]));
    }
  }
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(int((p.x() - w.x0) / w.resolution * scale), int(w.rows * scale - (p.y() - w.y0) / w.resolution * scale));
  };
  std::vector<cv::Point> pts;
  for (const Eigen::Vector2d& p : path) pts.push_back(px(p));
  cv::polylines(map, pts, false, kBlack, 4, cv::LINE_AA);
  cv::polylines(map, pts, false, kWhite, 2, cv::LINE_AA);
  cv::circle(map, px(trial.start), 7, kWhite, 2, cv::LINE_AA);
  cv::circle(map, px(trial.goal), 7, kWhite, -1, cv::LINE_AA);
  if (!pts.empty()) cv::drawMarker(map, pts.back(), cv::Scalar(0, 0, 255), cv::MARKER_TILTED_CROSS, 18, 3);
  std::vector<std::string> lines;
  const std::size_t split = caption.find("; ");
  lines.push_back(caption.substr(0, split));
  if (split != std::string::npos) lines.push_back(caption.substr(split + 2));
  const int head = 8 + 18 * int(lines.size());
  cv::Mat img(map.rows + head, std::max(map.cols, 360), CV_8UC3, kWhite);
  map.copyTo(img(cv::Rect(0, head, map.cols, map.rows)));
  for (std::size_t i = 0; i < lines.size(); ++i) text(img, lines[i], cv::Point(4, 16 + 18 * int(i)), 0.4);
  return img;
}

cv::Mat tilePictures(const std::vector<cv::Mat>& pictures, const std::string& title, int per_row) {
  per_row = std::max(per_row, 1);
  std::vector<cv::Mat> rows;
  int width = 400;
  for (std::size_t i = 0; i < pictures.size(); i += std::size_t(per_row)) {
    int h = 0, wsum = 0;
    for (std::size_t j = i; j < std::min(pictures.size(), i + per_row); ++j) {
      h = std::max(h, pictures[j].rows);
      wsum += pictures[j].cols + 8;
    }
    cv::Mat row(h + 8, wsum, CV_8UC3, kWhite);
    int x = 0;
    for (std::size_t j = i; j < std::min(pictures.size(), i + per_row); ++j) {
      pictures[j].copyTo(row(cv::Rect(x, 0, pictures[j].cols, pictures[j].rows)));
      x += pictures[j].cols + 8;
    }
    width = std::max(width, row.cols);
    rows.push_back(row);
  }
  std::vector<std::string> lines;
  std::stringstream ss(title);
  for (std::string line; std::getline(ss, line, '\n');) lines.push_back(line);
  const int head = 12 + 24 * int(std::max<std::size_t>(lines.size(), 1));
  int height = head;
  for (const cv::Mat& r : rows) height += r.rows;
  cv::Mat img(height, width, CV_8UC3, kWhite);
  for (std::size_t i = 0; i < lines.size(); ++i) text(img, lines[i], cv::Point(8, 24 + 24 * int(i)), i ? 0.45 : 0.6);
  int y = head;
  for (const cv::Mat& r : rows) {
    r.copyTo(img(cv::Rect(0, y, r.cols, r.rows)));
    y += r.rows;
  }
  return img;
}

}  // namespace trav_costmap::eval
