# cdist::ccd — motions, motion bounds, bodies on FCL and the conservative-advancement loop.
# The only layer that includes FCL (ARCHITECTURE.md).
find_package(fcl REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
file(GLOB CDIST_CCD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cdist_ccd ${CDIST_CCD_SOURCES})
add_library(cdist::ccd ALIAS cdist_ccd)
set_target_properties(cdist_ccd PROPERTIES EXPORT_NAME ccd OUTPUT_NAME cdist_ccd)
target_include_directories(cdist_ccd PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cdist_ccd PUBLIC cdist::core fcl PRIVATE nlohmann_json::nlohmann_json Threads::Threads
  $<BUILD_INTERFACE:cdist_warnings>)
# Robot CCD (cdist::robot_ccd) on top of this layer and cdist::robot.
add_subdirectory(robot)
