# cdist::core — geometry core: mesh input, convex hull, screw decomposition, DISP engine.
# It knows nothing of FCL. Every .cpp below src/core (and its subfolders) belongs to it.
file(GLOB_RECURSE CDIST_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(cdist_core ${CDIST_CORE_SOURCES})
add_library(cdist::core ALIAS cdist_core)
set_target_properties(cdist_core PROPERTIES EXPORT_NAME core OUTPUT_NAME cdist)
target_include_directories(cdist_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
find_package(Threads REQUIRED)
target_link_libraries(cdist_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE Qhull::qhull_r assimp::assimp $<BUILD_INTERFACE:cdist_warnings>)
# The public classes hold fixed-size Eigen objects (a Pose is a 4×4 matrix), laid out by
# Eigen's static alignment, which follows the architecture flags: 16 bytes for portable
# x86-64 (and for Debian's FCL), 64 under -march=native on an AVX-512 machine. One value for
# the library and every program built against it (this definition is PUBLIC, and in the
# pkg-config files; include/cdist/pose.hpp refuses to compile with another), so neither's
# flags can change a class's layout under the other.
target_compile_definitions(cdist_core PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
