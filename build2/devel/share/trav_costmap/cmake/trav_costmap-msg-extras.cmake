set(trav_costmap_MESSAGE_FILES "/work/main/msg/TraversabilityMap.msg")
set(trav_costmap_SERVICE_FILES "")
