# The installed package: one export set per part (trav_costmap_<part>Targets.cmake) and one config,
# trav_costmapConfig.cmake, that imports only the parts a consumer asks for and finds only the
# packages those parts need:
#   find_package(trav_costmap REQUIRED COMPONENTS core)   # Eigen, PCL, OpenCV; no yaml-cpp, urdfdom
#   find_package(trav_costmap REQUIRED)                    # every part whose packages are found
#
# Which packages a part needs is read from the part's own link interface (INTERFACE_LINK_LIBRARIES:
# its PUBLIC links, and for a static library its PRIVATE ones as $<LINK_ONLY:...>), so it follows
# the part's CMakeLists. TRAV_LINK_PACKAGES maps link items to the find_package() call that provides
# them; an imported target (a name with ::) missing from it stops the configuration.

# Regular expression on a link item, then the find_package() arguments ("|" between packages).
set(TRAV_LINK_PACKAGES
  "^Eigen3::" "Eigen3 3.3 NO_MODULE"
  "^pcl_|^PCL::|^Boost::" "PCL 1.10 COMPONENTS common octree"  # PCL_LIBRARIES lists PCL's Boost too
  "^opencv_" "OpenCV 4 COMPONENTS core imgproc imgcodecs"
  "^nlohmann_json::" "nlohmann_json 3"
  "^Threads::" "Threads"
  "^yaml-cpp" "yaml-cpp"
  "^urdfdom|^console_bridge::" "urdfdom")  # urdfdom_LIBRARIES lists its console_bridge too

# The find_package() arguments for one link item ("" for a plain library name the linker finds).
function(trav_package_of item part out)
  set(table ${TRAV_LINK_PACKAGES})
  list(LENGTH table n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET table ${i} pattern)
    list(GET table ${j} package)
    if(item MATCHES "${pattern}")
      set(${out} "${package}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  if(item MATCHES "::")
    message(FATAL_ERROR "TravPackage.cmake: part '${part}' links '${item}', which no entry of TRAV_LINK_PACKAGES "
                        "provides; add the find_package() call a consumer needs for it")
  endif()
  set(${out} "" PARENT_SCOPE)
endfunction()

# Sets <out_parts> (the parts part's link interface names) and <out_packages> ("|"-joined
# find_package() arguments of its external links).
function(trav_part_interface part out_parts out_packages)
  get_target_property(links trav_costmap_${part} INTERFACE_LINK_LIBRARIES)
  set(parts "")
  set(packages "")
  foreach(item IN LISTS links)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item MATCHES "^trav_costmap_(.+)$")
      list(APPEND parts ${CMAKE_MATCH_1})
    elseif(item AND NOT item MATCHES "^\\$<")
      trav_package_of("${item}" ${part} package)
      if(package)
        list(APPEND packages "${package}")
      endif()
    endif()
  endforeach()
  list(REMOVE_DUPLICATES parts)
  list(REMOVE_DUPLICATES packages)
  list(JOIN packages "|" packages)
  set(${out_parts} "${parts}" PARENT_SCOPE)
  set(${out_packages} "${packages}" PARENT_SCOPE)
endfunction()

# Writes and installs the config and version files into `destination`, after every part exists.
# `config_path` / `version_path`: where to write them in the build tree (the ROS build writes them
# over the ones catkin_package() generated for its install space, so the installed tree has one).
function(trav_install_package_config destination config_path version_path)
  get_property(parts GLOBAL PROPERTY TRAV_PARTS)
  set(table "set(_trav_costmap_parts ${parts})\n")
  set(earlier "")
  foreach(part IN LISTS parts)
    trav_part_interface(${part} part_deps packages)
    foreach(dep IN LISTS part_deps)
      if(NOT dep IN_LIST earlier)
        message(FATAL_ERROR "TravPackage.cmake: part '${part}' links '${dep}', which is added after it; "
                            "add_subdirectory(src/${dep}) must come first (the config imports in that order)")
      endif()
    endforeach()
    list(APPEND earlier ${part})
    string(APPEND table "set(_trav_costmap_${part}_parts ${part_deps})\n"
                        "set(_trav_costmap_${part}_packages \"${packages}\")\n")
  endforeach()
  set(TRAV_PART_TABLE "${table}")
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/trav_costmapConfig.cmake.in ${config_path}
    INSTALL_DESTINATION ${destination})
  write_basic_package_version_file(${version_path} COMPATIBILITY SameMinorVersion)
  install(FILES ${config_path} ${version_path} DESTINATION ${destination})
endfunction()
