// trav_segment: runs the Fast-SCNN segmentation (C++ engine) on images: one image to a label PNG, or
// a folder of trav_sim --image-dir pairs to per-class IoU (the C++ side of the model card's numbers).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/seg/segmenter.hpp"

using namespace trav_costmap;

namespace {

const char* kUsage = R"(usage: trav_segment --weights FILE (--image IMG --out LABELS.png | --eval-dir DIR) [options]

Semantic segmentation of RGB images with Fast-SCNN on the Eigen engine (launch_docs/segmentation.md).

  --image IMG        an image (any format OpenCV reads); writes --out: 8-bit class ids, and with
                     --color also <out>_color.png in the classes' display colours
  --eval-dir DIR     every DIR/<stem>_rgb.png with its DIR/<stem>_label.png (trav_sim --image-dir):
                     prints one JSON line with per-class IoU, mean IoU over the classes present (with
                     and without unknown = sky), pixel accuracy and the median time per image

options:
  --weights FILE     Fast-SCNN weights (e.g. weights/fastscnn.safetensors)
  --threads N        inference threads (default: 2)
  --max-images N     --eval-dir: the first N pairs only (default: all)
  --color            --image: also write the display-colour picture
  --help             this text
)";

int evalDir(seg::Segmenter& segmenter, const std::string& dir, long max_images) {
  std::vector<std::string> stems;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().string();
    if (name.size() > 8 && name.compare(name.size() - 8, 8, "_rgb.png") == 0) stems.push_back(name.substr(0, name.size() - 8));
  }
  std::sort(stems.begin(), stems.end());
  if (stems.empty()) throw std::invalid_argument(dir + ": no *_rgb.png images (record them with trav_sim --image-dir)");
  if (max_images > 0 && static_cast<std::size_t>(max_images) < stems.size()) stems.resize(static_cast<std::size_t>(max_images));
  const std::size_t n = kNumSemanticClasses;
  std::vector<std::uint64_t> cm(n * n, 0);
  std::vector<double> ms;
  cv::Mat labels;
  for (std::size_t k = 0; k < stems.size(); ++k) {
    const cv::Mat bgr = cv::imread(stems[k] + "_rgb.png", cv::IMREAD_COLOR);
    const cv::Mat truth = cv::imread(stems[k] + "_label.png", cv::IMREAD_UNCHANGED);
    if (bgr.empty() || truth.empty() || truth.type() != CV_8UC1 || truth.size() != bgr.size())
      throw std::invalid_argument(stems[k] + ": missing or mismatching _rgb.png / _label.png (8-bit label of the same size)");
    const auto t0 = std::chrono::steady_clock::now();
    segmenter.segment(bgr, labels, seg::ChannelOrder::kBgr);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    for (int i = 0; i < truth.rows * truth.cols; ++i) {
      const std::size_t t = std::min<std::size_t>(truth.data[i], n - 1), p = labels.data[i];
      ++cm[t * n + p];
    }
    std::fprintf(stderr, "\r[%zu/%zu] %s", k + 1, stems.size(), std::filesystem::path(stems[k]).filename().c_str());
  }
  std::fprintf(stderr, "\n");
  std::string iou = "{";
  double sum = 0, sum_obj = 0, tp_all = 0, total = 0;
  int present = 0, present_obj = 0;
  for (std::size_t c = 0; c < n; ++c) {
    std::uint64_t truth = 0, pred = 0;
    for (std::size_t j = 0; j < n; ++j) {
      truth += cm[c * n + j];
      pred += cm[j * n + c];
    }
    const double tp = static_cast<double>(cm[c * n + c]);
    tp_all += tp;
    total += static_cast<double>(truth);
    char buf[64];
    if (truth == 0) {
      std::snprintf(buf, sizeof buf, "%s\"%s\": null", c ? ", " : "", std::string(kSemanticClasses[c].name).c_str());
    } else {
      const double v = tp / static_cast<double>(truth + pred - cm[c * n + c]);
      sum += v;
      ++present;
      if (c != semantic::kUnknown) {
        sum_obj += v;
        ++present_obj;
      }
      std::snprintf(buf, sizeof buf, "%s\"%s\": %.4f", c ? ", " : "", std::string(kSemanticClasses[c].name).c_str(), v);
    }
    iou += buf;
  }
  iou += "}";
  std::sort(ms.begin(), ms.end());
  std::printf("{\"images\": %zu, \"miou\": %.4f, \"miou_without_unknown\": %.4f, \"pixel_accuracy\": %.4f, "
              "\"ms_per_image_median\": %.2f, \"threads\": %d, \"iou\": %s}\n",
              stems.size(), present ? sum / present : 0.0, present_obj ? sum_obj / present_obj : 0.0,
              total > 0 ? tp_all / total : 0.0, ms[ms.size() / 2], segmenter.network().threads(), iou.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage, {"weights", "image", "out", "eval-dir", "threads", "max-images"}, {"color"});
    if (opt.helpRequested()) return 0;
    if (!opt.has("weights")) throw std::invalid_argument("--weights is required (see --help)");
    const long threads = opt.getInt("threads", 2);
    if (threads < 1) throw std::invalid_argument("--threads must be >= 1");
    seg::Segmenter segmenter(opt.get("weights", ""), static_cast<int>(threads));
    if (opt.has("eval-dir")) return evalDir(segmenter, opt.get("eval-dir", ""), opt.getInt("max-images", 0));
    if (!opt.has("image") || !opt.has("out")) throw std::invalid_argument("give --image and --out, or --eval-dir (see --help)");
    const cv::Mat bgr = cv::imread(opt.get("image", ""), cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::invalid_argument("cannot read image " + opt.get("image", ""));
    const cv::Mat labels = segmenter.segment(bgr, seg::ChannelOrder::kBgr);
    const std::string out = opt.get("out", "");
    writePng(labels, out, "trav_segment");
    if (opt.has("color")) {
      cv::Mat color(labels.size(), CV_8UC3);
      for (int i = 0; i < labels.rows * labels.cols; ++i) {
        const auto& k = semanticClass(labels.data[i]);
        color.at<cv::Vec3b>(i / labels.cols, i % labels.cols) = cv::Vec3b(k.b, k.g, k.r);
      }
      const std::string stem = out.size() > 4 && out.compare(out.size() - 4, 4, ".png") == 0 ? out.substr(0, out.size() - 4) : out;
      writePng(color, stem + "_color.png", "trav_segment");
    }
    std::printf("trav_segment: %d x %d labels -> %s\n", labels.cols, labels.rows, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_segment: " << e.what() << "\n";
    return 2;
  }
}
