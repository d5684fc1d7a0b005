# The dense forest of the paper's "Simulation Setup": mostly flat, dense trees, high grass, stones,
# bushes and fallen trunks, 60 m x 60 m. Every key is documented in launch_docs/simulator.md.
terrain:
  size_x: 60
  size_y: 60
  resolution: 0.1
  amplitude: 0.6
  wavelength: 24
  octaves: 5
  persistence: 0.4
  tilt_deg: 0
  trail_width: 2.2
  trail_meander: 6
  trail_wavelength: 40
  low_grass_fraction: 0.4
objects:
  trees:         {density: 6.0, radius_min: 0.12, radius_max: 0.3, height_min: 6, height_max: 12}
  bushes:        {density: 1.5, radius_min: 0.4, radius_max: 0.9, height_min: 0.6, height_max: 1.3}
  rocks:         {density: 0.2, radius_min: 0.3, radius_max: 0.6, height_min: 0.3, height_max: 0.6}
  stones:        {density: 30, radius_min: 0.03, radius_max: 0.08, height_min: 0.03, height_max: 0.07}
  fallen_trunks: {density: 0.4, radius_min: 0.12, radius_max: 0.25, length_min: 2, length_max: 6}
  high_grass:    {density: 1.2, radius_min: 0.8, radius_max: 2.0, height_min: 0.5, height_max: 0.9}
  canopy_radius_ratio: 0.25
start_x: -26
start_y: 0
start_yaw: 0
routes:
  trail: {follow_trail: true, speed: 0.8}
  loop:
    speed: 0.8
    waypoints: [[-26, 0], [-15, 8], [-5, 12], [5, 4], [12, -8], [0, -15], [-12, -10], [-20, -2]]
  cross:
    speed: 1.0
    waypoints: [[-26, 0], [-10, -20], [10, -20], [25, 0], [10, 20], [-10, 20]]
