<!-- The costmap_2d layer plugin (built when costmap_2d is found; see README). -->
<library path="lib/libtrav_costmap_layer">
  <class name="trav_costmap/TraversabilityLayer" type="trav_costmap::TraversabilityLayer"
         base_class_type="costmap_2d::Layer">
    <description>
      Learned, risk-aware off-road traversability from a semantic point cloud and the robot's velocity.
    </description>
  </class>
</library>
