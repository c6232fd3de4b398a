# Unit tests of the CCD layer (cdist::ccd): motions, bounds, step inversion, bodies and
# distances, the conservative-advancement loop, scene parsing and the `cdist ccd` CLI.
# One executable per *_test.cpp; they may include ccd/src internals.
file(GLOB CDIST_CCD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${CDIST_CCD_TESTS})
  get_filename_component(name ${src} NAME_WE)
  cdist_add_test(ccd_${name} SOURCES ${src} LIBS cdist::ccd)
  target_include_directories(ccd_${name} PRIVATE ${PROJECT_SOURCE_DIR}/ccd/src)
endforeach()
# The convex fast paths are checked against the ground truth (tests/ccd_truth, added after
# this folder; the target is resolved when the build files are generated).
target_link_libraries(ccd_convex_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_cover_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_recall_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_periodic_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_relative_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_swept_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_far_test PRIVATE cdist_ccd_truth)
target_link_libraries(ccd_triangle_slabs_test PRIVATE cdist_ccd_truth)
