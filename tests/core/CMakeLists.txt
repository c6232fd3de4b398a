file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  cdist_add_test(core_${name} SOURCES ${src} LIBS cdist::core)
endforeach()
# The methods again with the point scans' portable version (two lanes; what processors
# without AVX2 run), chosen by CDIST_NO_X86_64_V3 (src/core/simd_lanes.hpp).
add_test(NAME core_disp_methods_portable_scans COMMAND core_disp_methods_test)
set_tests_properties(core_disp_methods_portable_scans PROPERTIES ENVIRONMENT "CDIST_NO_X86_64_V3=1")
