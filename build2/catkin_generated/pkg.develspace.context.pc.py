# generated from catkin/cmake/template/pkg.context.pc.in
CATKIN_PACKAGE_PREFIX = ""
PROJECT_PKG_CONFIG_INCLUDE_DIRS = "/work/main/build2/devel/include;/work/main/include;/usr/include/eigen3;/usr/include/pcl-1.13;/usr/include/opencv4".split(';') if "/work/main/build2/devel/include;/work/main/include;/usr/include/eigen3;/usr/include/pcl-1.13;/usr/include/opencv4" != "" else []
PROJECT_CATKIN_DEPENDS = "roscpp;roslib;sensor_msgs;nav_msgs;std_msgs;geometry_msgs;tf2;tf2_ros;tf2_eigen;tf2_msgs;rosbag_storage;dynamic_reconfigure;rosgraph_msgs;std_srvs;diagnostic_msgs;message_runtime".replace(';', ' ')
PKG_CONFIG_LIBRARIES_WITH_PREFIX = "-ltrav_costmap_core;-ltrav_costmap_nn;-ltrav_costmap_costmap;-ltrav_costmap_dataset;-ltrav_costmap_seg;-ltrav_costmap_sim;-ltrav_costmap_ros;-ltrav_costmap_sim_bag;-lpcl_common;-lpcl_octree;-lboost_system;-lboost_filesystem;-lboost_date_time;-lboost_iostreams;-lboost_serialization;-lopencv_core;-lopencv_imgproc;-lopencv_imgcodecs".split(';') if "-ltrav_costmap_core;-ltrav_costmap_nn;-ltrav_costmap_costmap;-ltrav_costmap_dataset;-ltrav_costmap_seg;-ltrav_costmap_sim;-ltrav_costmap_ros;-ltrav_costmap_sim_bag;-lpcl_common;-lpcl_octree;-lboost_system;-lboost_filesystem;-lboost_date_time;-lboost_iostreams;-lboost_serialization;-lopencv_core;-lopencv_imgproc;-lopencv_imgcodecs" != "" else []
PROJECT_NAME = "trav_costmap"
PROJECT_SPACE_DIR = "/work/main/build2/devel"
PROJECT_VERSION = "0.1.0"
PROJECT_LIB_DIR = "lib"
