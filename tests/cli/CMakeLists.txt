# Tests of the cdist command-line tool: the built executable end to end (its path comes from
# CDIST_BINARY), and the CLI's CSV reader and atomic writer as units.
find_package(nlohmann_json 3 REQUIRED)
cdist_add_test(cli_disp_test SOURCES cli_disp_test.cpp LIBS cdist::core nlohmann_json::nlohmann_json)
cdist_add_test(cli_demo_test SOURCES cli_demo_test.cpp LIBS cdist::core)
cdist_add_test(cli_audit_test SOURCES cli_audit_test.cpp LIBS cdist::core nlohmann_json::nlohmann_json)
cdist_add_test(cli_csv_test SOURCES csv_test.cpp ${PROJECT_SOURCE_DIR}/src/cli/pose_csv.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/output_file.cpp LIBS cdist::core)
# The end-to-end tests run the executable: building them builds it. Its path is also compiled
# in, for when CDIST_BINARY is not set (e.g. running a test executable by hand).
foreach(t cli_disp_test cli_demo_test cli_csv_test cli_audit_test)
  target_compile_definitions(${t} PRIVATE CDIST_BINARY_PATH="$<TARGET_FILE:cdist_cli>")
endforeach()
add_dependencies(cli_disp_test cdist_cli)
add_dependencies(cli_demo_test cdist_cli)
add_dependencies(cli_audit_test cdist_cli)
# `cdist ccd` end to end, where the build has the CCD layer.
if(TARGET cdist::ccd)
  cdist_add_test(cli_ccd_audit_test SOURCES cli_ccd_audit_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_ccd_audit_test PRIVATE CDIST_BINARY_PATH="$<TARGET_FILE:cdist_cli>")
  add_dependencies(cli_ccd_audit_test cdist_cli)
endif()
