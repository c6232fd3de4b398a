# cdist_bench_table2: the C-DIST paper's Table 2 (articulated DISP with link culling) on the
# Puma 560 with a 3-DOF planar base and the ABB IRB 2400. See docs/robot_benchmarks.md.
if(NOT TARGET cdist::robot)
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/robot ${PROJECT_BINARY_DIR}/src/robot)
endif()
add_executable(cdist_bench_table2 table2_main.cpp)
# tests/support/mesh_paths.hpp finds the real models; it needs the source directory.
target_include_directories(cdist_bench_table2 PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(cdist_bench_table2 PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdist_bench_table2 PRIVATE cdist::robot cdist_warnings)

# cdist_bench_edges: edge validation — certified robot CCD (both bounds) against 1 % and 0.1 %
# discrete checkers, missed collisions against the ground truth of tests/robot_ccd.
if(TARGET cdist::robot_ccd)
  add_executable(cdist_bench_edges edges_main.cpp ${PROJECT_SOURCE_DIR}/tests/robot_ccd/robot_truth.cpp)
  target_include_directories(cdist_bench_edges PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/robot_ccd)
  target_compile_definitions(cdist_bench_edges PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(cdist_bench_edges PRIVATE cdist::robot_ccd fcl cdist_warnings)

  # cdist_bench_self: self-collision edges (both bounds) against the same ground truth.
  add_executable(cdist_bench_self self_collision_main.cpp ${PROJECT_SOURCE_DIR}/tests/robot_ccd/robot_truth.cpp)
  target_include_directories(cdist_bench_self PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/robot_ccd
                             ${PROJECT_SOURCE_DIR}/bench/common)
  target_compile_definitions(cdist_bench_self PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(cdist_bench_self PRIVATE cdist::robot_ccd fcl cdist_warnings)
endif()

# cdist_bench_obstacles: edge queries of the UR5 among 10 … 10,000 boxes (how robot CCD scales
# with the number of obstacles).
if(TARGET cdist::robot_ccd)
  add_executable(cdist_bench_obstacles obstacles_main.cpp)
  target_include_directories(cdist_bench_obstacles PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench/common)
  target_compile_definitions(cdist_bench_obstacles PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(cdist_bench_obstacles PRIVATE cdist::robot_ccd cdist_warnings)
endif()

# cdist_bench_chain_self: self-collision edge queries of chains of 6 … 48 box links (how robot
# CCD scales with the number of self-collision pairs).
if(TARGET cdist::robot_ccd)
  add_executable(cdist_bench_chain_self chain_self_main.cpp)
  target_include_directories(cdist_bench_chain_self PRIVATE ${PROJECT_SOURCE_DIR}/bench/common)
  target_link_libraries(cdist_bench_chain_self PRIVATE cdist::robot_ccd cdist_warnings)
endif()
