# One library per layer of ../shared/DESIGN.md. A layer links only the layers below it, so a
# higher include in a lower layer fails to build.
add_library(improv_base
  base/base64.cpp
  base/diagnostics.cpp
  base/names.cpp
  base/random.cpp
  base/read_file.cpp
  base/source.cpp
  base/stage_clock.cpp
  base/utf8.cpp
)
target_include_directories(improv_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(improv_base PUBLIC fmt::fmt)

# Bodies and keyframed motion as runtime data (models, clips, curves), below the language and
# the body.
add_library(improv_motion motion/clip.cpp motion/model.cpp)
target_link_libraries(improv_motion PUBLIC improv_base)

add_library(improv_lang
  lang/lexer.cpp
  lang/parser.cpp
  lang/printer.cpp
  lang/prelude.cpp
  lang/resolver.cpp
  lang/rule_code.cpp
  lang/scene.cpp
  lang/loader.cpp
  lang/aliasing.cpp
  lang/name_index.cpp
  lang/renaming.cpp
  lang/formatter.cpp
  lang/joint_names.cpp
)
target_link_libraries(improv_lang PUBLIC improv_base improv_motion)

add_library(improv_mind
  mind/decision.cpp
  mind/evaluator.cpp
  mind/mind.cpp
)
target_link_libraries(improv_mind PUBLIC improv_lang)

add_library(improv_signal
  signal/noise.cpp
  signal/interpolant.cpp
)
target_link_libraries(improv_signal PUBLIC improv_lang)

# The rig and animation layers live in their own folders' CMakeLists.
add_subdirectory(rig)
add_subdirectory(anim)

add_library(improv_world
  world/blackboard.cpp
  world/directives.cpp
  world/extensions.cpp
  world/stage.cpp
  world/step_log.cpp
  world/thread_pool.cpp
  world/json.cpp
  world/live_stage.cpp
  world/trace.cpp
)
# oneTBB: the threads a stage steps on (world/thread_pool.cpp is its only user).
target_link_libraries(improv_world PUBLIC improv_mind improv_anim Boost::headers PRIVATE TBB::tbb)
target_include_directories(improv_world PUBLIC ${PROJECT_SOURCE_DIR}/include)

# Importers: files from animation tools (BVH motion, glTF models and animations, the latter
# parsed by tinygltf) to the motion layer's runtime data.
add_library(improv_io io/bvh_reader.cpp io/gltf_reader.cpp io/motion_files.cpp)
target_link_libraries(improv_io PUBLIC improv_lang improv_motion improv_base)

# The language server (improv lsp), with no I/O of its own: above the language only.
add_library(improv_lsp
  lsp/transport.cpp
  lsp/server.cpp
  lsp/keyword_help.cpp
)
target_link_libraries(improv_lsp PUBLIC improv_lang PRIVATE nlohmann_json::nlohmann_json)

# The viewer server. What its clients meet — who may connect, what they say and get back, the
# page's files — holds no socket, so the fuzzers drive it too; the sessions over HTTP and a
# WebSocket (Boost.Beast) are not part of the fuzz build.
add_library(improv_server_core
  server/access.cpp
  server/inspector.cpp
  server/messages.cpp
  server/pose_frame.cpp
  server/scene_description.cpp
  server/scene_editor.cpp
  server/web_files.cpp
)
target_link_libraries(improv_server_core PUBLIC improv_world Boost::headers nlohmann_json::nlohmann_json)
if(NOT IMPROV_FUZZ)
  add_library(improv_server server/viewer_server.cpp server/file_watcher.cpp)
  target_link_libraries(improv_server PUBLIC improv_server_core PRIVATE Threads::Threads)
endif()

# The net layer: everything NATS, over nats.c (Debian's libnats-dev), which no other layer sees.
if(NOT IMPROV_FUZZ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NATS REQUIRED IMPORTED_TARGET libnats)
  add_library(improv_net
    net/status.cpp
    net/nats_error.cpp
    net/message.cpp
    net/subscription.cpp
    net/connection.cpp
    net/key_value.cpp
    net/watch_queue.cpp
    net/watcher.cpp
  )
  target_include_directories(improv_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(improv_net PRIVATE PkgConfig::NATS Threads::Threads nlohmann_json::nlohmann_json)

  # A stage on NATS (docs/NETWORK.md): the bucket's keys, the node that runs minds and the node
  # that shows them, as adapters of a live stage.
  add_library(improv_replication
    net/stage_keys.cpp
    net/stage_record.cpp
    net/published_scene.cpp
    net/permissions.cpp
    net/outbox.cpp
    net/mind_node.cpp
    net/body_node.cpp
    net/claims.cpp
    net/holders.cpp
    net/forwarder.cpp
    net/worker.cpp
    net/stage_node.cpp
  )
  target_link_libraries(improv_replication PUBLIC improv_net improv_world
                        PRIVATE Threads::Threads nlohmann_json::nlohmann_json fmt::fmt)

  # Speech out: eSpeak NG (Debian's libespeak-ng-dev) behind one small adapter, which no other
  # layer sees.
  pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
  add_library(improv_speech speech/synthesizer.cpp speech/speech_worker.cpp
                            speech/soundtrack.cpp)
  target_link_libraries(improv_speech PUBLIC improv_world PRIVATE PkgConfig::ESPEAK Threads::Threads)
endif()
