# navigation.test's scene (over the forest preset): gentle ground without trees, a dense rock field
# between the start (-5, -5) and the goal (5, -5), and a waypoint route that only exists to keep a
# corridor around the field free (solid objects stay route_clearance off route lines), so a path
# around the rocks always exists whatever the seed.
terrain: {amplitude: 0.25, octaves: 3, trail_width: 1.0, trail_meander: 0}   # a straight trail along y = 0
objects:
  trees: {density: 0}
  bushes: {density: 0.3}
  rocks: {density: 20.0, radius_min: 0.3, radius_max: 0.6, height_min: 0.3, height_max: 0.6}
  stones: {density: 10}
  fallen_trunks: {density: 0}
  high_grass: {density: 0}
  spawn_clearance: 2.5
  route_clearance: 1.6
start_x: -5
start_y: -5
start_yaw: 0
routes:
  corridor: {waypoints: [[-5, -5], [0, -10], [5, -5]]}
