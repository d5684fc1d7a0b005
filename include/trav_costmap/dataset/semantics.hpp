// Where the classes of a data set's patches come from: the recording's own semantic cloud (in the
// simulator: its true classes) or a segmenter run on the recorded camera images, as a robot
// without ground-truth classes gets them at run time (launch_docs/labels.md, "The patches'
// semantics"). The labels come from the IMU either way, so a drive gives the same labels with
// either semantics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trav_costmap {

/// The semantics of one drive of a data set (stored per drive in the file, dataset_io.hpp).
enum class Semantics : std::uint8_t {
  kTruth = 0,      ///< the recording's semantic cloud (trav_sim: the simulator's true classes)
  kSegmenter = 1,  ///< the segmenter's classes on the recorded RGB image + the recorded depth
};

/// What a data set is built with (trav_dataset --semantics).
enum class SemanticsChoice {
  kTruth,      ///< every drive with the recording's classes
  kSegmenter,  ///< every drive with the segmenter's classes
  kMix,        ///< every drive twice: once with the recording's classes, then once with the segmenter's
};

/// "truth" / "segmenter"; @throw std::invalid_argument naming the accepted values.
Semantics parseSemantics(const std::string& name);
std::string semanticsName(Semantics semantics);
/// "truth" / "segmenter" / "mix"; @throw std::invalid_argument naming the accepted values.
SemanticsChoice parseSemanticsChoice(const std::string& name);
std::string semanticsChoiceName(SemanticsChoice choice);

/// The drives one recording gives under `choice`, in the order they enter the data set:
/// {kTruth}, {kSegmenter}, or for kMix {kTruth, kSegmenter} (the mix rule; each copy is a drive of
/// its own, with its own seeded choice of views).
std::vector<Semantics> driveCopies(SemanticsChoice choice);

/// Whether `choice` needs the recorded camera images (and a segmenter).
bool needsSegmenter(SemanticsChoice choice);

}  // namespace trav_costmap
