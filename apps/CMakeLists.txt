add_executable(improv improv.cpp creds.cpp import.cpp live_reload.cpp lsp.cpp plot.cpp report.cpp share.cpp speech.cpp)
set_target_properties(improv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(improv PRIVATE improv_io improv_world improv_server improv_replication improv_lsp improv_speech CLI11::CLI11
                      crypt)
# The commit is the one the build was configured at (cmake reruns when HEAD moves).
find_package(Git QUIET)
set(IMPROV_COMMIT "unknown commit")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
  if(NOT failed)
    set(IMPROV_COMMIT "commit ${commit}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/HEAD)
    if(EXISTS ${PROJECT_SOURCE_DIR}/.git/refs/heads/main)
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                   ${PROJECT_SOURCE_DIR}/.git/refs/heads/main)
    endif()
  endif()
endif()
target_compile_definitions(improv PRIVATE IMPROV_WEB_ROOT="${PROJECT_SOURCE_DIR}/web"
                           IMPROV_VERSION="${PROJECT_VERSION}" IMPROV_COMMIT="${IMPROV_COMMIT}")

# Installed: the command, its page (with the parts of three.js it imports), the examples, a man
# page made from --help, and bash completion.
include(GNUInstallDirs)
install(TARGETS improv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(web ${PROJECT_SOURCE_DIR}/web)
install(FILES ${web}/index.html ${web}/viewer.js ${web}/panel.js ${web}/inspector.js
              ${web}/steering.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web)
install(FILES ${web}/node_modules/three/build/three.module.js
              ${web}/node_modules/three/build/three.core.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web/node_modules/three/build)
install(FILES ${web}/node_modules/three/examples/jsm/controls/OrbitControls.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web/node_modules/three/examples/jsm/controls)
install(FILES ${web}/node_modules/three/examples/jsm/loaders/GLTFLoader.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web/node_modules/three/examples/jsm/loaders)
install(FILES ${web}/node_modules/three/examples/jsm/utils/SkeletonUtils.js
              ${web}/node_modules/three/examples/jsm/utils/BufferGeometryUtils.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web/node_modules/three/examples/jsm/utils)
install(FILES ${web}/node_modules/three/LICENSE
        DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/web/node_modules/three)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/improv/examples
        FILES_MATCHING PATTERN "*.improv" PATTERN "*.bvh" PATTERN "*.gltf" PATTERN "*.glb"
        PATTERN extending EXCLUDE)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/improv.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME improv)
find_program(HELP2MAN help2man REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/improv.1
  COMMAND ${HELP2MAN} --no-info --no-discard-stderr
          --name "scripting interactive actors (Perlin & Goldberg, SIGGRAPH 1996)"
          --output ${CMAKE_CURRENT_BINARY_DIR}/improv.1 $<TARGET_FILE:improv>
  DEPENDS improv VERBATIM)
add_custom_target(improv-man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/improv.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/improv.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
