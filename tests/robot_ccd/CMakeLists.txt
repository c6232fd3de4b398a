# Tests of cdist::robot_ccd against an independent ground truth (robot_truth.hpp: FCL distances
# with a Lipschitz-certified bisection) and the `cdist ccd-robot` command.
if(NOT TARGET cdist::robot_ccd)
  return()
endif()
add_library(robot_ccd_truth STATIC robot_truth.cpp)
target_include_directories(robot_ccd_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robot_ccd_truth PUBLIC cdist::robot fcl PRIVATE cdist_warnings)
file(GLOB ROBOT_CCD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${ROBOT_CCD_TESTS})
  get_filename_component(name ${src} NAME_WE)
  cdist_add_test(robot_ccd_${name} SOURCES ${src} LIBS cdist::robot_ccd robot_ccd_truth)
endforeach()
# The CLI test runs the executable (tests/cli/cli_run.hpp).
if(TARGET robot_ccd_cli_ccd_robot_test)
  add_dependencies(robot_ccd_cli_ccd_robot_test cdist_cli)
  target_include_directories(robot_ccd_cli_ccd_robot_test PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/robot)
  target_compile_definitions(robot_ccd_cli_ccd_robot_test PRIVATE CDIST_BINARY_PATH="$<TARGET_FILE:cdist_cli>")
endif()
# The loop test drives ccd/robot's internal loop (advance.hpp) directly, which includes ccd/src.
if(TARGET robot_ccd_loop_test)
  target_include_directories(robot_ccd_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/ccd/robot ${PROJECT_SOURCE_DIR}/ccd/src)
endif()
