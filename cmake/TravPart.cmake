# trav_add_part(<part> <sources>...): the library of one ROS-free part, trav_costmap_<part> with the
# alias trav_costmap::<part>: the project's headers, our warnings (private), installed with its own
# export set, trav_costmap_<part>Targets.cmake in TRAV_CMAKE_DIR (the package config imports only
# the parts a consumer asks for; cmake/TravPackage.cmake). Native builds (TRAV_COSTMAP_NATIVE) pass -march=native on to consumers of the
# installed library: Eigen's object layout depends on the instruction set, and a consumer compiled for
# the x86-64 baseline against AVX-512 objects corrupts memory.
function(trav_add_part part)
  set(target trav_costmap_${part})
  add_library(${target} ${ARGN})
  add_library(trav_costmap::${part} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${part})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE ${TRAV_WARNINGS})
  if(TRAV_COSTMAP_NATIVE)
    target_compile_options(${target} INTERFACE $<INSTALL_INTERFACE:-march=native>)
  endif()
  install(TARGETS ${target} EXPORT ${target}Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ${target}Targets NAMESPACE trav_costmap:: DESTINATION ${TRAV_CMAKE_DIR})
  set_property(GLOBAL APPEND PROPERTY TRAV_PARTS ${part})
endfunction()
