// Side-slope and rollover risk for the traversability labels (launch_docs/labels.md).
//
// A rigid vehicle standing on a slope of angle θ transfers weight to its downhill wheels; the static
// load transfer ratio is LTR = tan θ / tan θ_c, where θ_c = atan(half base / centre-of-mass height)
// is its static stability angle (the tilt at which all weight rests on the downhill wheels and it
// starts to tip: half the track for a side slope, half the wheelbase for a climb). The rollover
// margin 1 − LTR (clipped to [0, 1]) is 1 on level ground and 0 at the tipping point. The label
// combines it with the bumpiness risk level α as min(α, margin): the worse of the two dangers.
#pragma once

#include <vector>

namespace trav_costmap {

/// The vehicle's geometry for static stability [m].
struct StabilityGeometry {
  double half_track = 0;      ///< half the distance between the left and right wheels
  double half_wheelbase = 0;  ///< half the distance between the front and rear axles
  double com_height = 0;      ///< centre of mass above the ground
};

/// The smaller of the roll (atan(half_track / com_height)) and pitch (atan(half_wheelbase /
/// com_height)) static stability angles [rad]: the label does not know which way the ground tilts.
/// @throw std::invalid_argument unless every field is finite and > 0.
double staticStabilityAngle(const StabilityGeometry& geometry);

/// 1 − tan(tilt) / tan(stability_angle), clipped to [0, 1]; `tilt` [rad] is the angle between the
/// body's z axis and the vertical. NaN tilt gives NaN. @throw std::invalid_argument for a stability
/// angle outside (0, π/2).
double rolloverMargin(double tilt, double stability_angle);

/// The label's per-sample risk: min(α, rolloverMargin(acos(up))), `up` = cos of the tilt (as in
/// riskLevels). NaN α stays NaN. @throw std::invalid_argument when the sizes differ or the angle is
/// invalid.
std::vector<double> withRolloverRisk(const std::vector<double>& alpha, const std::vector<double>& up,
                                     double stability_angle);

}  // namespace trav_costmap
