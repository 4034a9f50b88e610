add_executable(improv improv.cpp plot.cpp report.cpp)
set_target_properties(improv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(improv PRIVATE improv_world improv_server improv_replication CLI11::CLI11)
target_compile_definitions(improv PRIVATE IMPROV_WEB_ROOT="${PROJECT_SOURCE_DIR}/web")
