// The data set file: safetensors (the format the weights use too), readable from Python with
// training/trav_costmap/safetensors_io.py and no ROS. Tensors (N samples, M sequences, T steps):
//   patches         F16 [N, 7, P, P]  network channels (PatchChannel order, raw units)
//   velocity        F32 [N, 2]        v [m/s], ω [rad/s]
//   label           F32 [N]           ours: mean risk level α (1 = smooth)
//   hdif_bandpower  F32 [N]           1–30 Hz band power of a_z [(m/s²)²]
//   hdif_cost       F32 [N]           min–max normalised band power (HDIF's label is 1 − this)
//   trajectory      I32 [N]           drive index (names in the metadata)
//   time            F32 [N]           seconds since the drive's start
//   sequences       I32 [M, T]        indices of T consecutive samples of one drive
// __metadata__: format ("trav_costmap.dataset.v1"), config (JSON), calibration_mu, calibration_sigma,
// hdif_min, hdif_max, trajectories (JSON list of names), trajectory_semantics (JSON list, per drive:
// "truth" or "segmenter", where its patches' classes come from, semantics.hpp; absent in older
// files: every drive "truth"), segmenter (the weights file of the segmenter drives, only when there
// are any), counts (JSON).
#pragma once

#include <string>

#include "trav_costmap/dataset/dataset_builder.hpp"

namespace trav_costmap {

/// @throw std::runtime_error (nn::WeightsError) naming the path when it cannot be written.
void writeDataset(const Dataset& data, const DatasetConfig& config, const std::string& path);

/// Reads a file written by writeDataset. @throw nn::WeightsError naming the file and tensor.
Dataset readDataset(const std::string& path);

/// JSON of the counts, for summaries and the file's metadata.
std::string countsJson(const DatasetCounts& counts);

}  // namespace trav_costmap
