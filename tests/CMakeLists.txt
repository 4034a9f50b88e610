include(GoogleTest)

add_executable(improv_tests
  base/base64_test.cpp
  base/diagnostics_test.cpp
  base/read_file_test.cpp
  base/stage_clock_test.cpp
  base/utf8_test.cpp
  lang/lexer_test.cpp
  lang/parser_test.cpp
  lang/paper_test.cpp
  lang/resolver_test.cpp
  lang/opcodes_test.cpp
  lang/malformed_test.cpp
  lang/name_index_test.cpp
  lang/formatter_test.cpp
  lsp/transport_test.cpp
  lsp/server_test.cpp
  apps/check_test.cpp
  apps/extension_test.cpp
  mind/decision_test.cpp
  mind/evaluator_test.cpp
  mind/fuzzy_test.cpp
  mind/mind_test.cpp
  world/blackboard_test.cpp
  world/directives_test.cpp
  world/reload_test.cpp
  world/remote_test.cpp
  world/stage_test.cpp
  world/take_test.cpp
  world/threads_test.cpp
  world/trace_test.cpp
  world/imported_travel_test.cpp
  world/speaker_test.cpp
  signal/interpolant_gather_test.cpp
  signal/interpolant_test.cpp
  signal/noise_test.cpp
  io/bvh_reader_test.cpp
  io/gltf_reader_test.cpp
  motion/curve_test.cpp
)
target_link_libraries(improv_tests PRIVATE improv_world improv_lsp improv_io nlohmann_json::nlohmann_json
                      TBB::tbb GTest::gtest_main)
# The threaded stage's tests run BM_StageStep's crowd (bench/crowd_scene.h).
target_include_directories(improv_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_compile_definitions(improv_tests PRIVATE
  IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IMPROV_BINARY="$<TARGET_FILE:improv>"
  IMPROV_EXTENSION_EXAMPLE="$<TARGET_FILE:improv_extension_example>")
add_dependencies(improv_tests improv improv_extension_example)
gtest_discover_tests(improv_tests DISCOVERY_TIMEOUT 60)

# The animation engine's tests are one executable of their own (tests/anim/CMakeLists.txt).
add_subdirectory(anim)
add_subdirectory(server)
add_subdirectory(net)
add_subdirectory(clients)
add_subdirectory(speech)

# Style is never a review topic: every C and C++ file must be as clang-format (.clang-format) writes it.
find_program(CLANG_FORMAT clang-format REQUIRED)
file(GLOB_RECURSE IMPROV_CXX_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp
  ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
  ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.cpp
  ${PROJECT_SOURCE_DIR}/clients/*.c ${PROJECT_SOURCE_DIR}/clients/*.h)
add_test(NAME Style.ClangFormat COMMAND ${CLANG_FORMAT} --dry-run -Werror ${IMPROV_CXX_FILES})

# The stage's allocation test replaces the global allocator, so it is an executable of its own.
add_executable(improv_stage_alloc_tests world/alloc_test.cpp)
target_link_libraries(improv_stage_alloc_tests PRIVATE improv_world GTest::gtest_main)
target_include_directories(improv_stage_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_compile_definitions(improv_stage_alloc_tests PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(improv_stage_alloc_tests DISCOVERY_TIMEOUT 60)

# The page in a real browser (tests/browser): Debian's chromium driven by playwright-core.
find_program(NODE node REQUIRED)
add_test(NAME Browser.Page COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/browser/page.test.mjs)
set_tests_properties(Browser.Page PROPERTIES TIMEOUT 180 ENVIRONMENT
  "IMPROV_SOURCE_DIR=${PROJECT_SOURCE_DIR};IMPROV_BINARY=$<TARGET_FILE:improv>;IMPROV_BINARY_DIR=${PROJECT_BINARY_DIR}")

# The editor grammars (editors/): the TextMate grammar run by vscode-textmate and vscode-oniguruma
# (web/node_modules) over every .improv file, the Vim syntax file, the VS Code extension's manifest.
add_test(NAME Editors.Grammar COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/editors/grammar.test.mjs)
set_tests_properties(Editors.Grammar PROPERTIES TIMEOUT 60 ENVIRONMENT "IMPROV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The language server (improv lsp) driven by vscode-jsonrpc (web/node_modules), as an editor does.
add_test(NAME Lsp.JsonRpc COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/lsp/lsp.test.mjs)
set_tests_properties(Lsp.JsonRpc PROPERTIES TIMEOUT 60 ENVIRONMENT
  "IMPROV_SOURCE_DIR=${PROJECT_SOURCE_DIR};IMPROV_BINARY=$<TARGET_FILE:improv>")

# Improv installed into a temporary prefix and run from another folder (tests/apps).
add_test(NAME Install.TheInstalledCommandRunsFromAnyFolder
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Install.TheInstalledCommandRunsFromAnyFolder PROPERTIES TIMEOUT 120)
