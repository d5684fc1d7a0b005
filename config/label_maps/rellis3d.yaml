# RELLIS-3D (Jiang, Osteen, Wigness, Saripalli: "RELLIS-3D Dataset: Data, Benchmarks and Analysis",
# ICRA 2021) -> trav_costmap's class table (include/trav_costmap/core/semantic_classes.hpp).
# The ids and names are the data set's published ontology (ontology.yaml / the README's label
# table at github.com/unmannedlab/RELLIS-3D); ids it does not use (2, 11, 13, ...) are not listed
# and count as unmapped (unknown) if they ever appear.
#
# Choices where the two tables differ (edit them for your robot):
#  - solid things without a class of their own (vehicle, object, building, person, fence, barrier)
#    map to rock: impassable, so lethal in the costmap whatever the network predicts;
#  - water maps to rock as well (deep water is not drivable, and no class says "water"); puddle and
#    mud, which the robot drives through, map to ground;
#  - tree and pole map to trunk; asphalt and concrete to trail (smooth driving surface); rubble to
#    stone; grass (RELLIS-3D does not split low and tall grass) to low_grass.
name: rellis3d
labels:
  0: void
  1: dirt
  3: grass
  4: tree
  5: pole
  6: water
  7: sky
  8: vehicle
  9: object
  10: asphalt
  12: building
  15: log
  17: person
  18: fence
  19: bush
  23: concrete
  27: barrier
  31: puddle
  33: mud
  34: rubble
map:
  void: unknown
  dirt: ground
  grass: low_grass
  tree: trunk
  pole: trunk
  water: rock
  sky: unknown
  vehicle: rock
  object: rock
  asphalt: trail
  building: rock
  log: fallen_trunk
  person: rock
  fence: rock
  bush: bush
  concrete: trail
  barrier: rock
  puddle: ground
  mud: ground
  rubble: stone
