# cdist::robot_ccd — certified CCD of a robot on a joint-space segment against a static
# environment (conservative advancement per link with the joint-space bounds of cdist::robot
# on the rigid CCD layer's distances). Public header ccd/include/cdist/ccd/robot_ccd.hpp.
if(NOT TARGET cdist::robot)
  return()
endif()
file(GLOB CDIST_ROBOT_CCD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cdist_robot_ccd ${CDIST_ROBOT_CCD_SOURCES})
add_library(cdist::robot_ccd ALIAS cdist_robot_ccd)
set_target_properties(cdist_robot_ccd PROPERTIES EXPORT_NAME robot_ccd OUTPUT_NAME cdist_robot_ccd)
# ../src: the rigid layer's internals the loop uses each turn (PairDistance, hullGap, pointToBody).
target_include_directories(cdist_robot_ccd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../src)
# CDIST_HAS_ROBOT_CCD lets the CLI's cmd_ccd_robot.cpp compile only when it links this target.
target_compile_definitions(cdist_robot_ccd INTERFACE $<BUILD_INTERFACE:CDIST_HAS_ROBOT_CCD=1>)  # not exported to users
target_link_libraries(cdist_robot_ccd PUBLIC cdist::robot cdist::ccd
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:cdist_warnings>)
