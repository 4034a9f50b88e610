# The viewer server against real clients on a free loopback port: in this process, and as the
# `improv serve` process an operator runs; and the inspector's messages, without a socket.
add_executable(improv_server_tests viewer_server_test.cpp serve_process_test.cpp inspector_test.cpp live_reload_test.cpp scene_editor_test.cpp)
target_link_libraries(improv_server_tests PRIVATE improv_server Boost::headers nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(improv_server_tests PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IMPROV_BINARY="$<TARGET_FILE:improv>")
add_dependencies(improv_server_tests improv)
gtest_discover_tests(improv_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
