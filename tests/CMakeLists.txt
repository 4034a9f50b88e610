include(GoogleTest)

add_executable(improv_tests
  base/diagnostics_test.cpp
  lang/lexer_test.cpp
  lang/parser_test.cpp
  lang/paper_test.cpp
  lang/resolver_test.cpp
  lang/malformed_test.cpp
  apps/check_test.cpp
  signal/noise_test.cpp
)
target_link_libraries(improv_tests PRIVATE improv_lang improv_signal GTest::gtest_main)
target_compile_definitions(improv_tests PRIVATE
  IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IMPROV_BINARY="$<TARGET_FILE:improv>")
add_dependencies(improv_tests improv)
gtest_discover_tests(improv_tests DISCOVERY_TIMEOUT 60)
