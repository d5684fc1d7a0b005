<!-- Nodelets of trav_costmap. -->
<library path="lib/libtrav_costmap_traversability_nodelet">
  <class name="trav_costmap/TraversabilityNodelet" type="trav_costmap::ros_adapter::TraversabilityNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      traversability_node in a nodelet manager: predicts the traversability grid once per semantic
      cloud and publishes it (~grid) for every TraversabilityLayer, rviz and other consumers.
    </description>
  </class>
</library>
<library path="lib/libtrav_costmap_segmentation_nodelet">
  <class name="trav_costmap/SegmentationNodelet" type="trav_costmap::ros_adapter::SegmentationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Fast-SCNN segmentation of an RGB-D camera's colour image into the semantic point cloud the
      traversability layer consumes.
    </description>
  </class>
</library>
