# Tests of cdist::robot: URDF reading, forward kinematics, articulated DISP, joint-space bounds.
if(NOT TARGET cdist::robot)
  # Until the top-level CMakeLists adds src/robot itself.
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/robot ${PROJECT_BINARY_DIR}/src/robot)
endif()
file(GLOB ROBOT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${ROBOT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  cdist_add_test(robot_${name} SOURCES ${src} LIBS cdist::robot)
  target_include_directories(robot_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# The end-to-end CLI test runs the executable (tests/cli/cli_run.hpp).
if(TARGET robot_cli_robot_test)
  add_dependencies(robot_cli_robot_test cdist_cli)
  target_include_directories(robot_cli_robot_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(robot_cli_robot_test PRIVATE CDIST_BINARY_PATH="$<TARGET_FILE:cdist_cli>")
  find_package(nlohmann_json 3 REQUIRED)  # reads the --timing line
  target_link_libraries(robot_cli_robot_test PRIVATE nlohmann_json::nlohmann_json)
endif()
