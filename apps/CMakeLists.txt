add_executable(improv improv.cpp plot.cpp)
set_target_properties(improv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(improv PRIVATE improv_world CLI11::CLI11)
