// The camera's own ray caster (Bullet's ray test is ~10x too slow for 3 million rays per second):
// the terrain by a Lipschitz-bounded march (steps never overshoot the surface, so a ray converges
// in a few steps and leaves early when it points above the terrain), the objects by analytic
// intersection of their simple shapes, visited through the world's 2D object grid in ray order
// with early exit. High grass returns a point at a random depth inside its volume.
// Read-only on the World: one caster may serve several threads.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::sim {

struct RayHit {
  float t = 0;                        ///< distance along the unit ray [m]
  std::uint8_t label = 0;             ///< class id
  std::int32_t object = -1;           ///< index into World::objects(), -1 for the terrain
  Eigen::Vector3f normal{0, 0, 1};    ///< unit surface normal
};

class RayCaster {
 public:
  explicit RayCaster(const World& world);

  /// Nearest hit of the ray origin + t·dir, t in [t_min, t_max]. `dir` must be unit length.
  /// `key` seeds the random depth inside grass (the same key gives the same result).
  bool cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_min, float t_max,
            std::uint64_t key, RayHit& hit) const;

  /// Whether cast() would hit anything (the same answer, `key` as there), stopping at the first hit
  /// instead of looking for the nearest: the camera's shadow test towards the sun.
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_min, float t_max,
                std::uint64_t key) const;

  /// The terrain alone (for tests and the wheels' debugging).
  bool castTerrain(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_min, float t_max,
                   float& t) const;

 private:
  bool castImpl(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_min, float t_max, std::uint64_t key,
                RayHit& hit, bool occlusion) const;
  bool castObject(const SceneObject& o, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_min,
                  float t_best, std::uint64_t key, std::uint32_t index, RayHit& hit) const;
  const World& world_;
};

}  // namespace trav_costmap::sim
