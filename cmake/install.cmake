# Installation: headers, libraries, an exported CMake package (find_package(cdist) gives
# cdist::core and, when built, cdist::robot, cdist::ccd and cdist::robot_ccd) and a pkg-config file.
include(CMakePackageConfigHelpers)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cdist DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(CDIST_EXPORT_TARGETS cdist_core)
set(CDIST_CONFIG_ROBOT FALSE)
set(CDIST_CONFIG_CCD FALSE)
if(TARGET cdist_robot)
  list(APPEND CDIST_EXPORT_TARGETS cdist_robot)
  set(CDIST_CONFIG_ROBOT TRUE)
endif()
if(TARGET cdist_ccd)
  list(APPEND CDIST_EXPORT_TARGETS cdist_ccd)
  set(CDIST_CONFIG_CCD TRUE)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/ccd/include/cdist DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
if(TARGET cdist_robot_ccd)
  list(APPEND CDIST_EXPORT_TARGETS cdist_robot_ccd)
endif()
install(TARGETS ${CDIST_EXPORT_TARGETS} EXPORT cdistTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT cdistTargets NAMESPACE cdist:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdist)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cdistConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cdistConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdist)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cdistConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cdistConfig.cmake ${PROJECT_BINARY_DIR}/cdistConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdist)
# A relocatable .pc file: the prefix is found from the file's own folder.
file(RELATIVE_PATH CDIST_PC_RELATIVE_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/cdist.pc.in ${PROJECT_BINARY_DIR}/cdist.pc @ONLY)
# The CCD library's: FCL's own .pc adds -std=c++11 to the flags, so a consumer puts its
# -std=c++17 after them (README).
configure_file(${PROJECT_SOURCE_DIR}/cmake/cdist-ccd.pc.in ${PROJECT_BINARY_DIR}/cdist-ccd.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cdist.pc ${PROJECT_BINARY_DIR}/cdist-ccd.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
