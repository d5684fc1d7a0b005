set(trav_costmap_MESSAGE_FILES "msg/TraversabilityMap.msg")
set(trav_costmap_SERVICE_FILES "")
