# The net layer (src/net) against real nats-servers each test starts on a free loopback port
# (nats_server.h) and stops.
find_program(NATS_SERVER nats-server PATHS /usr/sbin REQUIRED)
find_program(OPENSSL openssl REQUIRED)  # tls_test.cpp makes its certificates at test time
add_executable(improv_net_tests connection_test.cpp key_value_test.cpp watch_queue_test.cpp
               watcher_test.cpp stage_keys_test.cpp replication_test.cpp claims_test.cpp
               permissions_test.cpp holders_test.cpp leaf_test.cpp forwarding_test.cpp
               tls_test.cpp published_scene_test.cpp reload_test.cpp)
target_link_libraries(improv_net_tests PRIVATE improv_replication improv_io improv_net nlohmann_json::nlohmann_json
                      Boost::headers GTest::gtest_main)
# The page's clients and `improv serve` as a process, shared with the viewer server's tests.
target_include_directories(improv_net_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_compile_definitions(improv_net_tests PRIVATE NATS_SERVER_BINARY="${NATS_SERVER}"
  OPENSSL_BINARY="${OPENSSL}" IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IMPROV_BINARY="$<TARGET_FILE:improv>")
add_dependencies(improv_net_tests improv)
gtest_discover_tests(improv_net_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 30)

# The stage directed and watched by nats.js (web/node_modules/nats), none of this project's code.
find_program(NODE node REQUIRED)
add_test(NAME Net.NatsJs COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/nats_js.test.mjs)
set_tests_properties(Net.NatsJs PROPERTIES TIMEOUT 60 ENVIRONMENT
  "IMPROV_BINARY=$<TARGET_FILE:improv>;NATS_SERVER=${NATS_SERVER};IMPROV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
