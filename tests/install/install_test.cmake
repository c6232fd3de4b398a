# Installs the built project into a fresh prefix and builds two consumers against it: one with
# find_package(cdist) (CMake package), one with pkg-config (cdist.pc); runs both, and the
# installed `cdist --help`. Arguments (-D): BUILD_DIR (the project's build), SOURCE_DIR (this
# folder), WORK_DIR (scratch), GENERATOR, CXX, MODE (cmake or pkgconfig).
cmake_minimum_required(VERSION 3.16)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
run_step("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run_step("installed cdist --help" "${prefix}/bin/cdist" --help)

if(MODE STREQUAL "cmake")
  run_step("configuring the find_package consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/consumer"
    -B "${WORK_DIR}/consumer-build" -G "${GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_PACKAGE_NO_SYSTEM_PACKAGE_REGISTRY=ON)
  run_step("building the find_package consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build")
  run_step("running the find_package consumer" "${WORK_DIR}/consumer-build/consumer")
elseif(MODE STREQUAL "pkgconfig")
  find_program(PKG_CONFIG pkg-config REQUIRED)
  file(GLOB_RECURSE pc_files "${prefix}/*/cdist.pc")
  if(NOT pc_files)
    message(FATAL_ERROR "cdist.pc was not installed under ${prefix}")
  endif()
  list(GET pc_files 0 pc_file)
  get_filename_component(pc_dir "${pc_file}" DIRECTORY)
  set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
  # --static: the library is static unless BUILD_SHARED_LIBS, so its private dependencies are needed.
  run_step("pkg-config --cflags" ${PKG_CONFIG} --cflags cdist)
  separate_arguments(cflags UNIX_COMMAND "${step_output}")
  run_step("pkg-config --libs" ${PKG_CONFIG} --static --libs cdist)
  separate_arguments(libs UNIX_COMMAND "${step_output}")
  run_step("building the pkg-config consumer" ${CXX} -std=c++17 ${cflags} "${SOURCE_DIR}/consumer/consumer.cpp"
    -o "${WORK_DIR}/consumer-pc" ${libs})
  run_step("running the pkg-config consumer" "${WORK_DIR}/consumer-pc")
  # The CCD library (cdist-ccd.pc; FCL's flags carry -std=c++11: ours comes after them).
  run_step("pkg-config --cflags cdist-ccd" ${PKG_CONFIG} --cflags cdist-ccd)
  separate_arguments(cflags UNIX_COMMAND "${step_output}")
  run_step("pkg-config --libs cdist-ccd" ${PKG_CONFIG} --static --libs cdist-ccd)
  separate_arguments(libs UNIX_COMMAND "${step_output}")
  run_step("building the pkg-config CCD consumer" ${CXX} ${cflags} -std=c++17 "${SOURCE_DIR}/consumer/ccd_consumer.cpp"
    -o "${WORK_DIR}/ccd-consumer-pc" ${libs})
  run_step("running the pkg-config CCD consumer" "${WORK_DIR}/ccd-consumer-pc")
  # Built for AVX-512 (compiled only), the flags keep the library's layout; without the
  # alignment they carry, pose.hpp refuses to compile, with a message saying what to add.
  if(CMAKE_HOST_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    run_step("compiling layout_check.cpp for x86-64-v4 with cdist-ccd's flags" ${CXX} ${cflags} -std=c++17
      -march=x86-64-v4 -fsyntax-only "${SOURCE_DIR}/consumer/layout_check.cpp")
    set(bare_cflags ${cflags})
    list(REMOVE_ITEM bare_cflags "-DEIGEN_MAX_STATIC_ALIGN_BYTES=16")
    execute_process(COMMAND ${CXX} ${bare_cflags} -std=c++17 -march=x86-64-v4 -fsyntax-only
      "${SOURCE_DIR}/consumer/layout_check.cpp" RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE err)
    if(code EQUAL 0 OR NOT err MATCHES "compile with -DEIGEN_MAX_STATIC_ALIGN_BYTES=16")
      message(FATAL_ERROR "without the alignment flag, an AVX-512 build of pose.hpp should be refused (${code}):\n${err}")
    endif()
  endif()
else()
  message(FATAL_ERROR "MODE must be cmake or pkgconfig")
endif()
