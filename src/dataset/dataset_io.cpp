#include "trav_costmap/dataset/dataset_io.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "trav_costmap/nn/safetensors.hpp"

namespace trav_costmap {

std::string countsJson(const DatasetCounts& c) {
  nlohmann::json j = {{"clouds", c.clouds},
                      {"cloud_points", c.cloud_points},
                      {"odometry", c.odometry},
                      {"imu", c.imu},
                      {"samples", c.samples},
                      {"dropped_no_label", c.dropped_no_label},
                      {"dropped_no_hdif", c.dropped_no_hdif},
                      {"dropped_sparse_patch", c.dropped_sparse_patch},
                      {"dropped_no_view", c.dropped_no_view},
                      {"out_of_order", c.out_of_order},
                      {"steady_imu", c.steady_imu},
                      {"driving_imu", c.driving_imu},
                      {"imu_without_orientation", c.imu_without_orientation},
                      {"dropped_balance", c.dropped_balance},
                      {"reference_speeds", c.reference_speeds},
                      {"labels_with_slip", c.labels_with_slip},
                      {"labels_lowered_by_traction", c.labels_lowered_by_traction}};
  return j.dump();
}

namespace {

// Per drive, "truth" or "segmenter"; a data set assembled by hand without them: every drive truth.
std::string semanticsJson(const Dataset& d) {
  if (!d.trajectory_semantics.empty() && d.trajectory_semantics.size() != d.trajectory_names.size())
    throw std::invalid_argument("writeDataset: " + std::to_string(d.trajectory_semantics.size()) +
                                " drive semantics for " + std::to_string(d.trajectory_names.size()) + " drives");
  std::vector<std::string> names;
  for (std::size_t k = 0; k < d.trajectory_names.size(); ++k)
    names.push_back(semanticsName(d.trajectory_semantics.empty() ? Semantics::kTruth : d.trajectory_semantics[k]));
  return nlohmann::json(names).dump();
}

}  // namespace

void writeDataset(const Dataset& d, const DatasetConfig& config, const std::string& path) {
  using nn::DType;
  using nn::TensorToWrite;
  const auto n = static_cast<std::int64_t>(d.size());
  const std::int64_t P = d.patch_cells, T = config.sequence_length;
  std::vector<TensorToWrite> t;
  t.push_back({"patches", {n, 7, P, P}, d.patches, {}, DType::F16});
  t.push_back({"velocity", {n, 2}, d.velocity, {}, DType::F32});
  t.push_back({"label", {n}, d.label, {}, DType::F32});
  t.push_back({"hdif_bandpower", {n}, d.hdif_bandpower, {}, DType::F32});
  t.push_back({"hdif_cost", {n}, d.hdif_cost, {}, DType::F32});
  t.push_back({"trajectory", {n}, {}, d.trajectory, DType::I32});
  t.push_back({"time", {n}, d.time, {}, DType::F32});
  // A data set assembled by hand may have no view distances: written as 0 (global map).
  t.push_back({"view_distance", {n}, d.view_distance.size() == d.size() ? d.view_distance : std::vector<float>(d.size(), 0.0f), {}, DType::F32});
  // Hand-assembled data sets and those of drives without a reference speed: NaN (no slip known).
  t.push_back({"slip", {n}, d.slip.size() == d.size() ? d.slip : std::vector<float>(d.size(), NAN), {}, DType::F32});
  t.push_back({"sequences", {static_cast<std::int64_t>(d.sequences.size()) / std::max<std::int64_t>(1, T), T}, {},
               d.sequences, DType::I32});
  nlohmann::json cfg = {{"sample_period", config.sample_period},
                        {"sequence_length", config.sequence_length},
                        {"patch_size", config.patch_size},
                        {"resolution", config.resolution},
                        {"normal_window", config.features.window_size},
                        {"max_height", config.features.max_height},
                        {"voxel_size", config.voxel_size},
                        {"label_window", config.label_window},
                        {"hdif_window", config.hdif_window},
                        {"patch_view", patchViewName(config.patch_view)},
                        {"view_distance", {config.view_min_distance, config.view_max_distance}},
                        {"min_patch_valid", config.min_patch_valid},
                        {"traction", config.traction},
                        {"slip", {{"window", config.slip.window}, {"min_reference", config.slip.min_reference},
                                  {"settle", config.slip.settle}, {"settle_tolerance", config.slip.settle_tolerance}}},
                        {"hdif_band", {config.bandpower.f_min, config.bandpower.f_max}}};
  std::map<std::string, std::string> meta = {
      {"format", "trav_costmap.dataset.v1"},
      {"config", cfg.dump()},
      {"calibration_mu", std::to_string(d.calibration.mu)},
      {"calibration_sigma", std::to_string(d.calibration.sigma)},
      {"hdif_min", std::to_string(d.hdif_normalization.min)},
      {"hdif_max", std::to_string(d.hdif_normalization.max)},
      {"trajectories", nlohmann::json(d.trajectory_names).dump()},
      {"trajectory_semantics", semanticsJson(d)},
      {"counts", countsJson(d.counts)}};
  if (!d.segmenter.empty()) meta["segmenter"] = d.segmenter;
  nn::saveSafetensors(path, t, meta);
}

Dataset readDataset(const std::string& path) {
  const nn::SafetensorsFile f = nn::SafetensorsFile::load(path);
  if (f.metadata("format") != "trav_costmap.dataset.v1") {
    throw nn::WeightsError(path + ": not a trav_costmap data set (format '" + f.metadata("format") + "')");
  }
  Dataset d;
  d.patch_cells = static_cast<int>(f.info("patches").shape.at(2));
  d.patches = f.floats("patches");
  d.velocity = f.floats("velocity");
  d.label = f.floats("label");
  d.hdif_bandpower = f.floats("hdif_bandpower");
  d.hdif_cost = f.floats("hdif_cost");
  d.time = f.floats("time");
  // Data sets written before the per-frame views have no view distances: 0 (global map).
  d.view_distance = f.has("view_distance") ? f.floats("view_distance") : std::vector<float>(d.time.size(), 0.0f);
  // Data sets written before the slip was recorded: NaN.
  d.slip = f.has("slip") ? f.floats("slip") : std::vector<float>(d.time.size(), NAN);
  for (auto v : f.ints("trajectory")) d.trajectory.push_back(static_cast<std::int32_t>(v));
  for (auto v : f.ints("sequences")) d.sequences.push_back(static_cast<std::int32_t>(v));
  d.trajectory_names = nlohmann::json::parse(f.metadata("trajectories")).get<std::vector<std::string>>();
  // Files written before the semantics were recorded: every drive has the recording's classes.
  d.trajectory_semantics.assign(d.trajectory_names.size(), Semantics::kTruth);
  if (f.metadata().count("trajectory_semantics")) {
    const auto names = nlohmann::json::parse(f.metadata("trajectory_semantics")).get<std::vector<std::string>>();
    if (names.size() != d.trajectory_names.size())
      throw nn::WeightsError(path + ": " + std::to_string(names.size()) + " drive semantics for " +
                             std::to_string(d.trajectory_names.size()) + " drives");
    for (std::size_t k = 0; k < names.size(); ++k) d.trajectory_semantics[k] = parseSemantics(names[k]);
  }
  if (f.metadata().count("segmenter")) d.segmenter = f.metadata("segmenter");
  try {
    d.calibration = RiskCalibration(std::stod(f.metadata("calibration_mu")), std::stod(f.metadata("calibration_sigma")));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("data set '" + path + "': " + e.what());
  }
  d.hdif_normalization.min = std::stod(f.metadata("hdif_min"));
  d.hdif_normalization.max = std::stod(f.metadata("hdif_max"));
  d.counts.samples = d.label.size();
  return d;
}

}  // namespace trav_costmap
