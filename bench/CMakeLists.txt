# Benchmarks (Google Benchmark). Figures and dates go in bench/README.md.
add_executable(improv_bench
  check_bench.cpp
  decision_bench.cpp
  noise_bench.cpp
  stage_bench.cpp
)
target_compile_definitions(improv_bench PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
target_link_libraries(improv_bench PRIVATE improv_world PkgConfig::LUA benchmark::benchmark_main)

# The animation engine's benchmarks (bench/anim/CMakeLists.txt).
add_subdirectory(anim)
