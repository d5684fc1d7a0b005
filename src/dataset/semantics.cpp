#include "trav_costmap/dataset/semantics.hpp"

#include <stdexcept>

namespace trav_costmap {

Semantics parseSemantics(const std::string& name) {
  if (name == "truth") return Semantics::kTruth;
  if (name == "segmenter") return Semantics::kSegmenter;
  throw std::invalid_argument("semantics '" + name + "' is not one of: truth, segmenter");
}

std::string semanticsName(Semantics semantics) { return semantics == Semantics::kSegmenter ? "segmenter" : "truth"; }

SemanticsChoice parseSemanticsChoice(const std::string& name) {
  if (name == "truth") return SemanticsChoice::kTruth;
  if (name == "segmenter") return SemanticsChoice::kSegmenter;
  if (name == "mix") return SemanticsChoice::kMix;
  throw std::invalid_argument("semantics '" + name + "' is not one of: truth, segmenter, mix");
}

std::string semanticsChoiceName(SemanticsChoice choice) {
  switch (choice) {
    case SemanticsChoice::kSegmenter:
      return "segmenter";
    case SemanticsChoice::kMix:
      return "mix";
    default:
      return "truth";
  }
}

std::vector<Semantics> driveCopies(SemanticsChoice choice) {
  switch (choice) {
    case SemanticsChoice::kSegmenter:
      return {Semantics::kSegmenter};
    case SemanticsChoice::kMix:
      return {Semantics::kTruth, Semantics::kSegmenter};
    default:
      return {Semantics::kTruth};
  }
}

bool needsSegmenter(SemanticsChoice choice) { return choice != SemanticsChoice::kTruth; }

}  // namespace trav_costmap
