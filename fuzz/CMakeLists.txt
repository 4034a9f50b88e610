# libFuzzer targets, built with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# (configure with CXX=clang++ -DIMPROV_FUZZ=ON; `make fuzz` does).
add_executable(front_end_fuzzer front_end_fuzzer.cpp)
target_link_libraries(front_end_fuzzer PRIVATE improv_lang)
target_link_options(front_end_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(stage_fuzzer stage_fuzzer.cpp)
target_link_libraries(stage_fuzzer PRIVATE improv_world)
target_link_options(stage_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# The viewer server's inputs: HTTP requests (parsing, Host and Origin, paths to the page's
# files), and the messages of its WebSocket's clients.
foreach(target http_fuzzer messages_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE improv_server_core)
  target_compile_definitions(${target} PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The C client library's reader of events from the network.
add_executable(client_event_fuzzer client_event_fuzzer.cpp ${PROJECT_SOURCE_DIR}/clients/c/src/event.c)
target_include_directories(client_event_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/clients/c/include)
target_link_options(client_event_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# A body node's reading of the stage's bucket (docs/NETWORK.md), without NATS: stage_keys alone.
add_executable(stage_keys_fuzzer stage_keys_fuzzer.cpp ${PROJECT_SOURCE_DIR}/src/net/stage_keys.cpp
               ${PROJECT_SOURCE_DIR}/src/net/published_scene.cpp)
target_link_libraries(stage_keys_fuzzer PRIVATE improv_world improv_io nlohmann_json::nlohmann_json)
target_compile_definitions(stage_keys_fuzzer PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(stage_keys_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# The language server's input: framing, JSON-RPC and every request, as `improv lsp` reads them.
add_executable(lsp_fuzzer lsp_fuzzer.cpp)
target_link_libraries(lsp_fuzzer PRIVATE improv_lsp nlohmann_json::nlohmann_json)
target_link_options(lsp_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# The BVH reader (io/): any bytes as a motion file.
add_executable(bvh_fuzzer bvh_fuzzer.cpp)
target_link_libraries(bvh_fuzzer PRIVATE improv_io)
target_link_options(bvh_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# The glTF reader (io/, over tinygltf): any bytes as a model file.
add_executable(gltf_fuzzer gltf_fuzzer.cpp)
target_link_libraries(gltf_fuzzer PRIVATE improv_io)
target_link_options(gltf_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
