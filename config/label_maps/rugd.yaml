# RUGD (Wigness, Eum, Rogers, Han, Kwon: "A RUGD Dataset for Autonomous Navigation and Visual
# Perception in Unstructured Outdoor Environments", IROS 2019) -> trav_costmap's class table
# (include/trav_costmap/core/semantic_classes.hpp). The ids and names are the data set's published
# annotation colour map (RUGD_annotation-colormap.txt, ids 0-24).
#
# Choices where the two tables differ (edit them for your robot):
#  - solid things without a class of their own (vehicle, container, building, bicycle, person,
#    fence, sign, picnic-table) map to rock: impassable, so lethal in the costmap;
#  - water maps to rock as well (not drivable; no class says "water");
#  - tree and pole map to trunk; asphalt, concrete and bridge to trail (smooth driving surface);
#    gravel and rock-bed to stone (passable loose stones); sand and mulch to ground; grass to
#    low_grass.
name: rugd
labels:
  0: void
  1: dirt
  2: sand
  3: grass
  4: tree
  5: pole
  6: water
  7: sky
  8: vehicle
  9: container
  10: asphalt
  11: gravel
  12: building
  13: mulch
  14: rock-bed
  15: log
  16: bicycle
  17: person
  18: fence
  19: bush
  20: sign
  21: rock
  22: bridge
  23: concrete
  24: picnic-table
map:
  void: unknown
  dirt: ground
  sand: ground
  grass: low_grass
  tree: trunk
  pole: trunk
  water: rock
  sky: unknown
  vehicle: rock
  container: rock
  asphalt: trail
  gravel: stone
  building: rock
  mulch: ground
  rock-bed: stone
  log: fallen_trunk
  bicycle: rock
  person: rock
  fence: rock
  bush: bush
  sign: rock
  rock: rock
  bridge: trail
  concrete: trail
  picnic-table: rock
