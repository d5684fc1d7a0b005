#include "trav_costmap/core/synthetic_scene.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Rolling ground, a 15° ramp rising along +x in x ∈ [1.5, 3.5], y ∈ [-4, -1.5] (flat on top),
// and a 0.3 m step for y > 3.
double groundHeight(double x, double y) {
  double z = 0.06 * std::sin(0.9 * x) * std::cos(0.7 * y) - 0.132;  // base_link is 0.132 m up
  if (y > -4.0 && y < -1.5 && x > 1.5) z += std::tan(15.0 * kPi / 180.0) * (std::min(x, 3.5) - 1.5);
  if (y > 3.0) z += 0.3;
  return z;
}

std::uint8_t groundClass(double x, double y) {
  if (std::abs(y - 0.3 * std::sin(0.5 * x)) < 0.6) return semantic::kTrail;
  if (x < -2.0 && y < 0.0) return semantic::kLowGrass;
  return semantic::kGround;
}

struct Sphere {
  double x, y, z, r;
  std::uint8_t cls;
};

}  // namespace

SemanticCloud makeSyntheticScene(const SyntheticSceneConfig& config) {
  if (!std::isfinite(config.size) || config.size <= 0.0)
    throw std::invalid_argument("SyntheticSceneConfig: size must be positive [m]");
  if (!std::isfinite(config.noise_sigma) || config.noise_sigma < 0.0)
    throw std::invalid_argument("SyntheticSceneConfig: noise_sigma must be ≥ 0 [m]");
  if (!(config.invalid_fraction >= 0.0 && config.invalid_fraction <= 1.0))
    throw std::invalid_argument("SyntheticSceneConfig: invalid_fraction must be in [0, 1]");

  std::mt19937 rng(config.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, config.noise_sigma > 0 ? config.noise_sigma : 1.0);
  const double half = 0.5 * config.size;
  const double s = config.size / 10.0;  // object placement scales with the area

  const Sphere rock{2.5 * s, 2.0 * s, 0.0, 0.45, semantic::kRock};
  const Sphere bush{-3.0 * s, 2.5 * s, 0.2, 0.6, semantic::kBush};
  const double trunk_x = -1.0 * s, trunk_y = -3.0 * s, trunk_r = 0.2;
  const double grass_x0 = -4.5 * s, grass_x1 = -2.5 * s, grass_y0 = -1.0 * s, grass_y1 = 1.0 * s;

  std::vector<Sphere> stones;  // scattered in the right half, away from the other objects
  for (int i = 0; i < 40; ++i) {
    stones.push_back({-half + config.size * u01(rng), -half * u01(rng), 0.0, 0.04 + 0.02 * u01(rng),
                      semantic::kStone});
  }

  SemanticCloud cloud;
  cloud.reserve(config.num_points);
  auto emit = [&](double x, double y, double z, std::uint8_t cls) {
    SemanticPoint p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z + (config.noise_sigma > 0 ? noise(rng) : 0.0));
    p.rgba = packedColor(cls);
    p.label = cls;
    cloud.push_back(p);
  };
  auto onSphere = [&](const Sphere& o) {
    const double th = 2 * kPi * u01(rng), cz = 2 * u01(rng) - 1, sz = std::sqrt(1 - cz * cz);
    const double z0 = groundHeight(o.x, o.y) + o.z;
    const double z = z0 + o.r * cz;
    const double x = o.x + o.r * sz * std::cos(th), y = o.y + o.r * sz * std::sin(th);
    if (z >= groundHeight(x, y)) emit(x, y, z, o.cls);
  };

  while (cloud.size() < config.num_points) {
    const double pick = u01(rng);
    if (pick < 0.04) {
      onSphere(rock);
    } else if (pick < 0.08) {
      onSphere(bush);
    } else if (pick < 0.11) {  // trunk up to 2.2 m, canopy above it
      const double th = 2 * kPi * u01(rng);
      const double x = trunk_x + trunk_r * std::cos(th), y = trunk_y + trunk_r * std::sin(th);
      emit(x, y, groundHeight(x, y) + 2.4 * u01(rng), semantic::kTrunk);
    } else if (pick < 0.13) {
      const double th = 2 * kPi * u01(rng), r = 1.5 * std::sqrt(u01(rng));
      emit(trunk_x + r * std::cos(th), trunk_y + r * std::sin(th), 2.3 + 1.0 * u01(rng),
           semantic::kCanopy);
    } else if (pick < 0.18) {  // high grass: points spread through a 0.8 m volume
      const double x = grass_x0 + (grass_x1 - grass_x0) * u01(rng);
      const double y = grass_y0 + (grass_y1 - grass_y0) * u01(rng);
      emit(x, y, groundHeight(x, y) + 0.8 * u01(rng), semantic::kHighGrass);
    } else if (pick < 0.20) {  // a stone: a small bump of 4-6 cm
      const Sphere& st = stones[static_cast<std::size_t>(u01(rng) * stones.size()) % stones.size()];
      const double th = 2 * kPi * u01(rng), r = st.r * std::sqrt(u01(rng));
      const double x = st.x + r * std::cos(th), y = st.y + r * std::sin(th);
      emit(x, y, groundHeight(x, y) + std::sqrt(std::max(0.0, st.r * st.r - r * r)), semantic::kStone);
    } else {
      const double x = -half + config.size * u01(rng), y = -half + config.size * u01(rng);
      emit(x, y, groundHeight(x, y), groundClass(x, y));
    }
  }
  const auto invalid = static_cast<std::size_t>(config.invalid_fraction * cloud.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < invalid; ++i) {
    auto& p = cloud[static_cast<std::size_t>(u01(rng) * cloud.size()) % cloud.size()];
    p.x = p.y = p.z = nan;
  }
  return cloud;
}

}  // namespace trav_costmap
