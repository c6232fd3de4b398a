# The CCD benchmark (issue 4): cdist's loop with both bounds vs FCL's continuousCollide vs the
# ground truth, on generated rotating scenes; and, when Bullet is installed (Debian
# libbullet-dev, optional), Bullet's btContinuousConvexCollision on convex bodies.
if(NOT TARGET cdist::ccd)
  return()
endif()
if(NOT TARGET cdist_ccd_truth)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/ccd_truth ${CMAKE_CURRENT_BINARY_DIR}/ccd_truth)
endif()
add_executable(ccd_bench ccd_bench.cpp fcl_ccd.cpp)
target_include_directories(ccd_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(ccd_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_bench PRIVATE cdist::ccd cdist_ccd_truth cdist_warnings)

add_executable(ccd_convex_soup_bench convex_soup_bench.cpp)
target_include_directories(ccd_convex_soup_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_convex_soup_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_convex_soup_bench PRIVATE cdist::ccd cdist_warnings)

add_executable(ccd_warm_start_bench warm_start_bench.cpp)
target_include_directories(ccd_warm_start_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_warm_start_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_warm_start_bench PRIVATE cdist::ccd cdist_warnings)

add_executable(ccd_mesh_shape_bench mesh_shape_bench.cpp)
target_include_directories(ccd_mesh_shape_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/ccd/src ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_mesh_shape_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_mesh_shape_bench PRIVATE cdist::ccd cdist_warnings)

add_executable(ccd_body_build_bench body_build_bench.cpp)
target_include_directories(ccd_body_build_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_body_build_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_body_build_bench PRIVATE cdist::ccd cdist_warnings)

# Bullet (Debian libbullet-dev) is an optional, benchmark-only dependency.
find_package(Bullet QUIET)
if(BULLET_FOUND)
  add_executable(ccd_bullet_bench bullet_bench.cpp)
  target_include_directories(ccd_bullet_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests SYSTEM ${BULLET_INCLUDE_DIRS})
  target_compile_definitions(ccd_bullet_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(ccd_bullet_bench PRIVATE cdist::ccd cdist_ccd_truth ${BULLET_LIBRARIES} cdist_warnings)
else()
  message(STATUS "Bullet not found: ccd_bullet_bench is not built (optional; Debian libbullet-dev)")
endif()

add_executable(ccd_moving_together_bench moving_together_bench.cpp)
target_include_directories(ccd_moving_together_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/ccd/src ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_moving_together_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_moving_together_bench PRIVATE cdist::ccd cdist_ccd_truth cdist_warnings)

add_executable(ccd_batch_bench batch_bench.cpp)
target_include_directories(ccd_batch_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(ccd_batch_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_batch_bench PRIVATE cdist::ccd cdist_warnings)

add_executable(ccd_sliding_bench sliding_bench.cpp)
target_include_directories(ccd_sliding_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/ccd/src ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(ccd_sliding_bench PRIVATE CDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ccd_sliding_bench PRIVATE cdist::ccd cdist_ccd_truth cdist_warnings)
