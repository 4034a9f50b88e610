# Speech out (src/speech) with the real eSpeak NG and its installed voices.
add_executable(improv_speech_tests synthesizer_test.cpp)
target_link_libraries(improv_speech_tests PRIVATE improv_speech GTest::gtest_main)
gtest_discover_tests(improv_speech_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
