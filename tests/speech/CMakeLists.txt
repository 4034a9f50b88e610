# Speech out (src/speech) with the real eSpeak NG and its installed voices.
add_executable(improv_speech_tests synthesizer_test.cpp)
target_link_libraries(improv_speech_tests PRIVATE improv_speech GTest::gtest_main)
gtest_discover_tests(improv_speech_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# `say` on a stage, through `improv run` (each stage in a fresh process, as eSpeak NG needs).
add_executable(improv_say_tests say_test.cpp)
target_link_libraries(improv_say_tests PRIVATE improv_speech nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(improv_say_tests PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IMPROV_BINARY="$<TARGET_FILE:improv>")
add_dependencies(improv_say_tests improv)
gtest_discover_tests(improv_say_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
