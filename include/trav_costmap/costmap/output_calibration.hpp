// What the network's t means, and the map that makes it so (launch_docs/method.md, "Calibration").
//
// The network is trained to regress the risk label, which compresses its range: its mean on
// smooth ground is well below 1 and rough moments are under-estimated. The calibration turns its
// output into a probability with a physical meaning,
//   t = P(label ≥ threshold | the patch, v, ω),
// the chance that a drive over the cell at this speed stays clear of a high-risk moment: a jolt,
// a tilt near rollover, or a loss of traction (the label's three terms). It is a monotone
// piecewise-linear map from the raw output to t, fitted by isotonic regression on the validation
// split (training/calibrate.py) and stored in the weights file's metadata, so one file holds the
// network and the meaning of its output. Being monotone, it keeps every ranking (AUC) as it was.
#pragma once

#include <string>
#include <vector>

namespace trav_costmap {

class OutputCalibration {
 public:
  /// Knots (x raw output, y calibrated t): x strictly increasing, y non-decreasing in [0, 1], at
  /// least two, all finite. @throw std::invalid_argument naming `origin` and what is wrong.
  OutputCalibration(std::vector<float> x, std::vector<float> y, double threshold, std::string origin = "");
  /// From the JSON of the weights' metadata: {"threshold": 0.25, "x": [...], "y": [...], ...}.
  /// @throw std::invalid_argument naming `origin` and the key that is missing, mistyped or invalid.
  static OutputCalibration fromJson(const std::string& json, const std::string& origin);

  /// t for a raw output: linear between the knots, the end values beyond them; NaN stays NaN.
  float apply(float raw) const;
  /// In place, over n values.
  void apply(float* values, std::size_t n) const;

  double threshold() const { return threshold_; }  ///< the label level of the event
  const std::vector<float>& x() const { return x_; }
  const std::vector<float>& y() const { return y_; }

 private:
  std::vector<float> x_, y_;
  double threshold_;
};

}  // namespace trav_costmap
