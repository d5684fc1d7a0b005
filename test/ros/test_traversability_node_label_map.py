#!/usr/bin/env python3
"""rostest client for traversability_node with `label_map` (traversability_node_label_map.test): a
cloud labelled with RELLIS-3D ids (1 dirt, 4 tree). Through config/label_maps/rellis3d.yaml the tree
is a trunk and its cell lethal, the dirt ground; without the map (param ~mapped false) the same ids
are read as the class table's own (4 = high grass), so the tree's cell is not lethal."""
from __future__ import annotations

import sys
import unittest

import numpy as np
import rospy
import rostest

from test_traversability_node import TraversabilityNodeTest, cloud_msg, ground_with_trunk

RELLIS_DIRT, RELLIS_TREE = 1, 4


class LabelMapTest(TraversabilityNodeTest):
    def test_rellis_ids_through_the_label_map(self) -> None:
        pts = ground_with_trunk()
        pts[:, 4] = np.where(pts[:, 4] == pts[-1, 4], RELLIS_TREE, RELLIS_DIRT)  # the trunk's points last
        grid = self.send(lambda s: cloud_msg(pts, s))
        self.assertIsNotNone(grid, "no OccupancyGrid published")
        # Robot at (1, 2) facing +y: robot-frame (x, y) is odom (1 - y, 2 + x).
        tree = self.cell_at(grid, 1.0 - 1.05, 2.0 + 2.05)
        ahead = self.cell_at(grid, 1.0, 2.0 + 3.5)
        self.assertTrue(0 <= ahead < 100, f"the dirt ahead should be known and passable, got {ahead}")
        if rospy.get_param("~mapped"):
            self.assertEqual(tree, 100, "RELLIS-3D tree -> trunk: lethal")
        else:
            self.assertNotEqual(tree, 100, "without the map, id 4 is high grass: not lethal")


# Only this file's test: the base class brings setUp and the helpers, not its own tests.
for _name in dir(TraversabilityNodeTest):
    if _name.startswith("test"):
        setattr(LabelMapTest, _name, None)


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "traversability_node_label_map_test", LabelMapTest, sys.argv)
