// The summary of a data set as text (trav_dataset prints it after writing the file): the samples of
// each semantics, the labels' calibration, balance and histogram, and what was dropped and why.
// Every function returns whole lines, each indented by two spaces and ending in '\n'. What reading
// the bags found is added by ros_adapter::readingSummary (trav_costmap/ros/bag_drives.hpp).
#pragma once

#include <string>
#include <vector>

#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/semantics.hpp"

namespace trav_costmap {

/// One line: the samples and drives with the recording's classes and with the segmenter's.
/// @throw std::out_of_range for a sample whose drive has no semantics.
std::string semanticsSummary(const Dataset& data, SemanticsChoice choice);

/// The labels: the IMU calibration (fitted, or taken from the file `reference` where that is not
/// empty), the IMU samples without orientation (when there are any), each balance rule's outcome,
/// the label histogram in tenths with a bar of up to 50 '#', and the low:high cost ratio, high cost
/// being a label below `high_below` ("inf" without high-cost samples).
std::string labelSummary(const Dataset& data, double high_below, const std::vector<BalanceReport>& balance,
                         const std::string& reference);

/// The samples dropped and why, the 10th / 50th / 90th percentile of the patch views' distances
/// (PatchView::kFrame, with samples), and the traction term's counts (config.traction: applied or not).
std::string droppedSummary(const Dataset& data, const DatasetConfig& config);

/// One line per drive: its IMU rate and how many IMU samples the risk label's window spans at it.
std::string imuRateSummary(const Dataset& data, const DatasetConfig& config);

}  // namespace trav_costmap
