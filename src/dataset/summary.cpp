// The data set's summary lines.
#include "trav_costmap/dataset/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/core/string_format.hpp"

namespace trav_costmap {

std::string semanticsSummary(const Dataset& data, SemanticsChoice choice) {
  std::size_t n[2] = {0, 0}, drives[2] = {0, 0};
  for (std::int32_t t : data.trajectory) ++n[static_cast<int>(data.trajectory_semantics.at(std::size_t(t)))];
  for (Semantics s : data.trajectory_semantics) ++drives[static_cast<int>(s)];
  return formatString("  semantics %s: %zu samples of %zu drives with the recording's classes, %zu of %zu with the segmenter's\n",
                      semanticsChoiceName(choice).c_str(), n[0], drives[0], n[1], drives[1]);
}

namespace {

std::string calibrationLine(const Dataset& data, const std::string& reference) {
  if (!reference.empty())
    return formatString("  IMU calibration from %s: mu = %.4f, sigma = %.4f m/s^2\n", reference.c_str(),
                        data.calibration.mu, data.calibration.sigma);
  return formatString("  IMU calibration: mu = %.4f m/s^2 on %zu level steady samples, sigma = %.4f m/s^2 on %zu steady driving samples\n",
                      data.calibration.mu, data.counts.steady_imu, data.calibration.sigma, data.counts.driving_imu);
}

std::string balanceLines(const std::vector<BalanceReport>& balance) {
  std::string out;
  for (const BalanceReport& b : balance)
    out += formatString("  balance '%s': %zu drives, %zu high-cost sequences, %zu of %zu low-cost kept -> low:high = %.2f:1\n",
                        b.pattern.c_str(), b.drives, b.high, b.low_kept, b.low_before,
                        b.high ? double(b.low_kept) / double(b.high) : INFINITY);
  return out;
}

// The histogram of the labels in tenths and the low:high cost ratio.
std::string histogramLines(const Dataset& data, double high_below) {
  std::size_t hist[10] = {}, high = 0;
  for (float l : data.label) {
    ++hist[std::min(9, static_cast<int>(l * 10))];
    high += l < high_below;
  }
  std::string out = "  label histogram (alpha, 0 = rough .. 1 = smooth):\n";
  for (int b = 0; b < 10; ++b) {
    const int bar = data.size() ? static_cast<int>(50.0 * hist[b] / data.size()) : 0;
    out += formatString("    %.1f-%.1f %6zu %s\n", b / 10.0, (b + 1) / 10.0, hist[b], std::string(bar, '#').c_str());
  }
  return out + formatString("  low:high cost = %.2f:1 (high cost: label < %.2f, %zu samples)\n",
                            high ? double(data.size() - high) / high : INFINITY, high_below, high);
}

}  // namespace

std::string labelSummary(const Dataset& data, double high_below, const std::vector<BalanceReport>& balance,
                         const std::string& reference) {
  std::string out = calibrationLine(data, reference);
  if (data.counts.imu_without_orientation)
    out += formatString("  %zu IMU samples had no orientation: labelled as if level (no tilt compensation)\n",
                        data.counts.imu_without_orientation);
  return out + balanceLines(balance) + histogramLines(data, high_below);
}

std::string droppedSummary(const Dataset& data, const DatasetConfig& config) {
  std::string out = formatString(
      "  dropped: %zu without a risk label (IMU gap), %zu without a full HDIF window, %zu sparse patches, %zu without an earlier view, %zu out-of-order stamps, %zu by balancing\n",
      data.counts.dropped_no_label, data.counts.dropped_no_hdif, data.counts.dropped_sparse_patch,
      data.counts.dropped_no_view, data.counts.out_of_order, data.counts.dropped_balance);
  if (config.patch_view == PatchView::kFrame && data.size()) {
    std::vector<float> d = data.view_distance;
    std::sort(d.begin(), d.end());
    out += formatString("  patch views: one frame each, from %.1f / %.1f / %.1f m away (10th / 50th / 90th percentile)\n",
                        d[d.size() / 10], d[d.size() / 2], d[d.size() * 9 / 10]);
  }
  return out + formatString("  traction: %zu reference speeds; %zu labels with a slip, %zu of them lowered by the traction margin%s\n",
                            data.counts.reference_speeds, data.counts.labels_with_slip,
                            data.counts.labels_lowered_by_traction, config.traction ? "" : " (--no-traction: not applied)");
}

std::string imuRateSummary(const Dataset& data, const DatasetConfig& config) {
  std::string out;
  for (std::size_t d = 0; d < data.imu_rate.size() && d < data.trajectory_names.size(); ++d) {
    const double rate = data.imu_rate[d];
    const bool seg = d < data.trajectory_semantics.size() && data.trajectory_semantics[d] == Semantics::kSegmenter;
    out += formatString("  IMU rate %s%s: %.1f Hz, risk label over %.3f s = %zu samples\n", data.trajectory_names[d].c_str(),
                        seg ? " (segmenter)" : "", rate, config.label_window,
                        rate > 0.0 ? labelWindowSamples(config.label_window, rate) : std::size_t{0});
  }
  return out;
}

}  // namespace trav_costmap
