cmake_minimum_required(VERSION 3.20)
project(ptcr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PTCR_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(PTCR_ASAN "Build with AddressSanitizer" OFF)
option(PTCR_UBSAN "Build with UndefinedBehaviorSanitizer" OFF)
option(PTCR_NATIVE "Tune for the build machine (-march=native); off for portable binaries" OFF)
option(PTCR_BUILD_TESTS "Build the Catch2 test suite" ON)

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

add_subdirectory(engine)
add_subdirectory(renderer)
add_subdirectory(apps)
add_subdirectory(bench)

if(PTCR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
