# A consumer of the installed package: find_package(cdist) and the namespaced target.
cmake_minimum_required(VERSION 3.16)
project(cdist_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(cdist REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE cdist::core)
# cdist's classes keep the library's layout in a program built for AVX-512 (layout_check.cpp:
# compiled only, it need not run on this machine).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v4 CONSUMER_HAS_X86_64_V4)
if(CONSUMER_HAS_X86_64_V4 AND TARGET cdist::ccd)
  add_library(layout_check OBJECT layout_check.cpp)
  target_compile_options(layout_check PRIVATE -march=x86-64-v4)
  target_link_libraries(layout_check PRIVATE cdist::ccd)
endif()
