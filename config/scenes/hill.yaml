# The rugged hillside of the paper's "Simulation Setup": steep slopes (up to ~35 deg), high grass,
# bushes, rocks and trees, 60 m x 60 m. Every key is documented in launch_docs/simulator.md.
terrain:
  size_x: 60
  size_y: 60
  resolution: 0.1
  amplitude: 3.0
  wavelength: 30
  octaves: 5
  persistence: 0.45
  tilt_deg: 14
  trail_width: 2.0
  trail_meander: 8
  trail_wavelength: 50
  trail_smoothing: 0.9
  low_grass_fraction: 0.3
objects:
  trees:         {density: 0.8, radius_min: 0.12, radius_max: 0.25, height_min: 4, height_max: 9}
  bushes:        {density: 2.0, radius_min: 0.4, radius_max: 1.0, height_min: 0.5, height_max: 1.2}
  rocks:         {density: 1.5, radius_min: 0.3, radius_max: 0.9, height_min: 0.3, height_max: 0.8}
  stones:        {density: 50, radius_min: 0.04, radius_max: 0.12, height_min: 0.04, height_max: 0.10}
  fallen_trunks: {density: 0.0}
  high_grass:    {density: 2.5, radius_min: 0.8, radius_max: 2.2, height_min: 0.5, height_max: 1.0}
start_x: -26
start_y: 0
start_yaw: 0
routes:
  trail: {follow_trail: true, speed: 0.8}
  climb:   # switchbacks up the hill (the ground rises along +x)
    speed: 0.8
    waypoints: [[-26, 0], [-20, 10], [-14, 0], [-8, 10], [-2, 0], [4, 10], [10, 0]]
  traverse:
    speed: 0.8
    waypoints: [[-26, 0], [-20, -12], [-14, -20], [-4, -22], [4, -16]]
