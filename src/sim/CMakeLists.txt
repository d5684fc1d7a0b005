# trav_costmap::sim — the Bullet off-road simulator (ROS-free): terrain, objects, vehicle, sensors.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

trav_add_part(sim
  sim_config.cpp
  world.cpp
  ray_caster.cpp
  camera.cpp
  vehicle_model.cpp
  simulator.cpp
  climb.cpp
  route.cpp
  route_drive.cpp
  image_files.cpp)
# Bullet, urdfdom and yaml-cpp stay private: the public headers only use Eigen and the core types.
# (image_files.cpp writes PNGs with OpenCV, which comes with the core library.)
# BulletConfig.cmake gives paths relative to its root.
target_include_directories(trav_costmap_sim SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}
  ${urdfdom_INCLUDE_DIRS})
target_link_directories(trav_costmap_sim PRIVATE ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS})
target_link_libraries(trav_costmap_sim
  PUBLIC trav_costmap_core
  PRIVATE BulletDynamics BulletCollision LinearMath ${urdfdom_LIBRARIES} yaml-cpp Threads::Threads)
# The shipped URDF and scene presets are found through this path at run time (TRAV_SIM_DATA_DIR in
# the environment overrides it, e.g. for an installed copy).
target_compile_definitions(trav_costmap_sim PRIVATE TRAV_SIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/urdf ${PROJECT_SOURCE_DIR}/config
  DESTINATION ${CMAKE_INSTALL_DATADIR}/trav_costmap)
