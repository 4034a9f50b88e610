# Benchmarks (Google Benchmark). Figures and dates go in bench/README.md.
add_executable(improv_bench
  check_bench.cpp
  decision_bench.cpp
  import_bench.cpp
  noise_bench.cpp
  stage_bench.cpp
)
target_compile_definitions(improv_bench PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
target_link_libraries(improv_bench PRIVATE improv_world improv_io PkgConfig::LUA benchmark::benchmark_main)

# The animation engine's benchmarks (bench/anim/CMakeLists.txt).
add_subdirectory(anim)

# The C client library against a live stage (a nats-server and `improv serve --nats` it starts).
find_program(NATS_SERVER nats-server PATHS /usr/sbin REQUIRED)
add_executable(improv_client_bench client_bench.cpp)
target_link_libraries(improv_client_bench PRIVATE improv-client improv_net benchmark::benchmark_main)
target_compile_definitions(improv_client_bench PRIVATE NATS_SERVER_BINARY="${NATS_SERVER}"
  IMPROV_BINARY="$<TARGET_FILE:improv>" IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Replication of the blackboard over NATS (src/net against nats-servers it starts: one, and a hub
# with a leaf node).
add_executable(improv_net_bench net_bench.cpp)
target_link_libraries(improv_net_bench PRIVATE improv_replication improv_net benchmark::benchmark_main)
target_compile_definitions(improv_net_bench PRIVATE NATS_SERVER_BINARY="${NATS_SERVER}")

# Speech out: eSpeak NG's synthesis speed (src/speech).
add_executable(improv_speech_bench speech_bench.cpp)
target_link_libraries(improv_speech_bench PRIVATE improv_speech benchmark::benchmark_main)
