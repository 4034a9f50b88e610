# The C client library (clients/c), its source built again under AddressSanitizer and
# UndefinedBehaviorSanitizer with its tests, against real nats-servers (tests/net/nats_server.h).
find_program(NATS_SERVER nats-server PATHS /usr/sbin REQUIRED)
add_executable(improv_client_tests client_test.cpp ${PROJECT_SOURCE_DIR}/clients/c/src/client.c
               ${PROJECT_SOURCE_DIR}/clients/c/src/event.c)
target_include_directories(improv_client_tests PRIVATE ${PROJECT_SOURCE_DIR}/clients/c/include)
target_compile_options(improv_client_tests PRIVATE -fsanitize=address,undefined
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(improv_client_tests PRIVATE -fsanitize=address,undefined)
target_link_libraries(improv_client_tests PRIVATE improv_net PkgConfig::IMPROV_CLIENT_NATS
                      GTest::gtest_main)
target_compile_definitions(improv_client_tests PRIVATE NATS_SERVER_BINARY="${NATS_SERVER}"
  IMPROV_BINARY="$<TARGET_FILE:improv>" IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(improv_client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 30)

add_test(NAME CClient.InstallsAndBuildsWithPkgConfigAndCMake
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(CClient.InstallsAndBuildsWithPkgConfigAndCMake PROPERTIES TIMEOUT 120)

# The Python module over the library (clients/python): it loads the library, and a stage it
# cannot reach is an ImprovError with the library's reason.
find_program(PYTHON3 python3 REQUIRED)
add_test(NAME CClient.ThePythonModuleReportsTheLibrarysErrors
         COMMAND ${PYTHON3} ${PROJECT_SOURCE_DIR}/clients/python/examples/researcher.py
                 nats://127.0.0.1:1 lobby)
set_tests_properties(CClient.ThePythonModuleReportsTheLibrarysErrors PROPERTIES
  ENVIRONMENT "IMPROV_CLIENT_LIBRARY=$<TARGET_FILE:improv-client>"
  WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "researcher: no NATS server answers at nats://127.0.0.1:1"
  TIMEOUT 30)
