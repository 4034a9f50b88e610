cmake_minimum_required(VERSION 3.25)
project(improv VERSION 0.1 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(IMPROV_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(IMPROV_TESTS "Build the tests" ON)
option(IMPROV_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(IMPROV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Beast and Asio, for the viewer server
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)  # oneTBB, the threads of a parallel stage
if(NOT IMPROV_FUZZ)
  find_package(Threads REQUIRED)
endif()

add_subdirectory(src)

if(IMPROV_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(CLI11 REQUIRED)
add_subdirectory(apps)
add_subdirectory(clients/c)
add_subdirectory(examples/extending)

if(IMPROV_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(IMPROV_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# `cpack --config build/CPackConfig.cmake` makes a .deb of what `cmake --install` installs; its
# Depends come from the libraries the binaries link (dpkg-shlibdeps).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME improv)
set(CPACK_PACKAGE_CONTACT "The Improv founders")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Scripting interactive actors: english-style scripts for the minds and bodies of animated actors")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
include(CPack)
