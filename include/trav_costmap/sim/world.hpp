// The simulated world without physics: a heightfield terrain with a class per cell, and simple
// analytic objects (vertical cylinders, ellipsoids, capsules, boxes, grass volumes), each carrying a
// class id from the shared table. Physics (simulator.hpp) and the camera (ray_caster.hpp) both build
// on this one description, so what the vehicle hits is what the camera sees.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "trav_costmap/sim/sim_config.hpp"

namespace trav_costmap::sim {

/// Heightfield on a regular grid, heights at the grid's vertices. Between vertices the surface is
/// the two triangles Bullet's btHeightfieldTerrainShape builds (diagonal from (i+1, j) to (i, j+1)),
/// so the camera and the wheels see the same surface.
class Terrain {
 public:
  Terrain() = default;
  /// `nx` × `ny` vertices, spacing `resolution` [m], vertex (0, 0) at (x0, y0) [m].
  Terrain(int nx, int ny, double resolution, double x0, double y0);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution() const { return res_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double xMax() const { return x0_ + (nx_ - 1) * res_; }
  double yMax() const { return y0_ + (ny_ - 1) * res_; }
  float& at(int i, int j) { return h_[std::size_t(j) * nx_ + i]; }
  float at(int i, int j) const { return h_[std::size_t(j) * nx_ + i]; }
  const std::vector<float>& heights() const { return h_; }
  /// Class of the cell whose lower-left vertex is (i, j): ground, trail or low_grass.
  std::uint8_t& label(int i, int j) { return label_[std::size_t(j) * nx_ + i]; }
  std::uint8_t label(int i, int j) const { return label_[std::size_t(j) * nx_ + i]; }
  /// Class under (x, y) [m]; clamped to the map.
  std::uint8_t labelAt(double x, double y) const;

  /// Height [m] at (x, y) [m]; clamped to the map's edge outside it. Inline: the camera's ray
  /// march calls it tens of millions of times per second.
  float height(float x, float y) const {
    float gx = (x - float(x0_)) * inv_res_, gy = (y - float(y0_)) * inv_res_;
    gx = gx < 0.0f ? 0.0f : (gx > max_gx_ ? max_gx_ : gx);
    gy = gy < 0.0f ? 0.0f : (gy > max_gy_ ? max_gy_ : gy);
    const int i = int(gx), j = int(gy);
    const float u = gx - float(i), v = gy - float(j);
    const float* row = &h_[std::size_t(j) * std::size_t(nx_) + std::size_t(i)];
    const float h00 = row[0], h10 = row[1], h01 = row[nx_], h11 = row[nx_ + 1];
    // Same split as btHeightfieldTerrainShape without flipped edges: diagonal (i+1, j)–(i, j+1).
    if (u + v <= 1.0f) return h00 + u * (h10 - h00) + v * (h01 - h00);
    return h11 + (1.0f - u) * (h01 - h11) + (1.0f - v) * (h10 - h11);
  }
  /// Upward unit normal at (x, y).
  Eigen::Vector3f normal(float x, float y) const;
  bool inside(double x, double y) const { return x >= x0_ && y >= y0_ && x <= xMax() && y <= yMax(); }

  /// Recomputes the bounds and the Lipschitz constant after the heights changed.
  void finalize();
  float minHeight() const { return min_h_; }
  float maxHeight() const { return max_h_; }
  /// Tiles of kTileVertices × kTileVertices cells: per tile the largest |∇h| and height, so a ray
  /// march can skip a tile the ray passes above and take long steps where the ground is smooth.
  int tilesX() const { return tiles_x_; }
  int tilesY() const { return tiles_y_; }
  float tileSize() const { return float(kTileVertices * res_); }
  float tileGradient(int ti, int tj) const { return tile_grad_[std::size_t(tj) * std::size_t(tiles_x_) + std::size_t(ti)]; }
  float tileMaxHeight(int ti, int tj) const { return tile_max_[std::size_t(tj) * std::size_t(tiles_x_) + std::size_t(ti)]; }
  static constexpr int kTileVertices = 8;
  /// Super tiles of kSuperTiles × kSuperTiles tiles with their largest height: rays above the
  /// ground (most of the image's upper half) cross a whole super tile in one step.
  static constexpr int kSuperTiles = 8;
  float superTileSize() const { return float(kSuperTiles * kTileVertices * res_); }
  int superTilesX() const { return super_x_; }
  int superTilesY() const { return super_y_; }
  float superMaxHeight(int si, int sj) const { return super_max_[std::size_t(sj) * std::size_t(super_x_) + std::size_t(si)]; }

 private:
  int nx_ = 0, ny_ = 0;
  double res_ = 0.1, x0_ = 0, y0_ = 0;
  float inv_res_ = 10;
  float max_gx_ = 0, max_gy_ = 0;
  float inv_tile_ = 1;
  int tiles_x_ = 1, tiles_y_ = 1;
  std::vector<float> tile_grad_, tile_max_, super_max_;
  int super_x_ = 1, super_y_ = 1;
  std::vector<float> h_;
  std::vector<std::uint8_t> label_;
  float min_h_ = 0, max_h_ = 0;
};

enum class ShapeType : std::uint8_t {
  kCylinder,   ///< vertical cylinder: centre (x, y), z from centre.z - size.z to centre.z + size.z, radius size.x
  kEllipsoid,  ///< axis-aligned ellipsoid: centre, semi-axes size
  kCapsule,    ///< horizontal capsule: centre, radius size.x, half length size.y, axis at `yaw`
  kBox,        ///< box: centre, half extents size, rotated by `yaw` about z
  kGrass,      ///< grass volume: vertical cylinder like kCylinder, filled up to `grass_height` above the terrain
};

struct SceneObject {
  ShapeType shape = ShapeType::kEllipsoid;
  std::uint8_t label = 0;     ///< class id (semantic_classes.hpp)
  bool solid = true;          ///< a physics body (false: canopy, grass)
  Eigen::Vector3f center{0, 0, 0};  ///< [m] world
  Eigen::Vector3f size{1, 1, 1};    ///< [m], meaning per shape (see ShapeType)
  float yaw = 0;              ///< [rad]
  float grass_height = 0;     ///< kGrass: grass height above the terrain [m]

  /// Conservative horizontal bounding radius around center [m].
  float horizontalRadius() const;
  /// z range [m].
  float zMin() const;
  float zMax() const;
  /// The highest point of the shape above (x, y) [m], or -infinity where (x, y) is outside its
  /// vertical projection. kGrass: zMax inside its circle.
  float topAbove(double x, double y) const;
};

/// The trail as a polyline of its centre line (world x, y).
struct Trail {
  double width = 0;
  std::vector<Eigen::Vector2d> centre;
  /// Distance from (x, y) to the centre line [m] (infinity without a trail).
  double distance(double x, double y) const;
};

/// Terrain, trail and objects, with a 2D grid of object indices for fast queries.
class World {
 public:
  World() = default;
  World(Terrain terrain, std::vector<SceneObject> objects, Trail trail = {});

  /// The procedural world of `config` (terrain, trail, objects), deterministic in config.seed.
  /// @throw std::invalid_argument for an invalid config.
  static World generate(const SimConfig& config);

  const Terrain& terrain() const { return terrain_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  const Trail& trail() const { return trail_; }

  /// Object-grid cell size [m] and the indices of objects whose bounds touch cell (cx, cy),
  /// sorted by the objects' lowest point.
  double cellSize() const { return cell_; }
  int gridCols() const { return gcols_; }
  int gridRows() const { return grows_; }
  const std::uint32_t* cellBegin(int cx, int cy) const { return &cell_items_[cell_start_[cy * gcols_ + cx]]; }
  const std::uint32_t* cellEnd(int cx, int cy) const { return &cell_items_[cell_start_[cy * gcols_ + cx + 1]]; }
  double gridX0() const { return terrain_.x0(); }
  double gridY0() const { return terrain_.y0(); }

  /// Indices of the objects whose horizontal bounds overlap the disc (x, y, r).
  std::vector<std::uint32_t> objectsNear(double x, double y, double r) const;
  /// True when (x, y) lies inside a high-grass volume's footprint.
  bool inHighGrass(double x, double y) const;

  /// Compact bounds of each object for culling rays before the exact test.
  struct ObjectBounds {
    float cx, cy, radius, zmin, zmax;
  };
  const std::vector<ObjectBounds>& bounds() const { return bounds_; }

  /// Mean number of camera returns per metre of ray inside high grass [1/m].
  double grassDensity() const { return grass_density_; }
  void setGrassDensity(double per_metre) { grass_density_ = per_metre; }

 private:
  void buildGrid();
  Terrain terrain_;
  std::vector<SceneObject> objects_;
  Trail trail_;
  double cell_ = 2.0;
  double grass_density_ = 6.0;
  int gcols_ = 0, grows_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::vector<ObjectBounds> bounds_;
};

/// Ground truth for evaluation at `resolution` [m] over the terrain's extent: per cell the class
/// (solid object footprints over stones over high grass over the terrain's class) and the
/// traversability (0 under trunk, bush, rock, fallen trunk; 1 elsewhere). Row-major, row 0 at y0.
struct GroundTruthGrid {
  int cols = 0, rows = 0;
  double resolution = 0.1, x0 = 0, y0 = 0;
  std::vector<std::uint8_t> label;
  std::vector<std::uint8_t> traversable;  ///< 0 or 1
};
/// A cell is an obstacle (not traversable) where an impassable object's surface rises above the
/// terrain at the cell centre and starts below 2 m over it: the vertical projection of the part a
/// vehicle can touch. The part of a rock sunk into a slope, under the terrain, is not in it.
GroundTruthGrid groundTruthGrid(const World& world, double resolution = 0.1);

/// Flat world for tests: terrain of `size` [m] × `size` centred on the origin, tilted by
/// `tilt_deg` rising along +x, all ground, with `objects`.
World makeFlatWorld(double size, double tilt_deg = 0.0, std::vector<SceneObject> objects = {},
                    double resolution = 0.1);

}  // namespace trav_costmap::sim
