# An example of extending the language from C++ (include/improv/extensions.h).
add_executable(improv_extension_example heartbeat.cpp)
target_link_libraries(improv_extension_example PRIVATE improv_world)
set_target_properties(improv_extension_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
