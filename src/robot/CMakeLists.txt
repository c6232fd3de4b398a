# cdist::robot — articulated models: URDF input (urdfdom), forward kinematics, articulated
# DISP with link culling (paper §5) and joint-space motion bounds (ARCHITECTURE fact 8).
# Public headers in include/cdist/robot/; it knows nothing of FCL.
find_package(urdfdom REQUIRED)
file(GLOB CDIST_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cdist_robot ${CDIST_ROBOT_SOURCES})
add_library(cdist::robot ALIAS cdist_robot)
set_target_properties(cdist_robot PROPERTIES EXPORT_NAME robot OUTPUT_NAME cdist_robot)
target_include_directories(cdist_robot PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# CDIST_HAS_ROBOT lets the CLI's cmd_robot.cpp compile only when it is linked with this target.
target_compile_definitions(cdist_robot INTERFACE $<BUILD_INTERFACE:CDIST_HAS_ROBOT=1>)  # not exported to users
target_link_libraries(cdist_robot PUBLIC cdist::core
  PRIVATE urdfdom::urdfdom_model $<BUILD_INTERFACE:cdist_warnings>)
