# The animation engine's benchmark: one actor-frame of the humanoid (bench/README.md).
add_executable(improv_anim_bench body_bench.cpp)
target_link_libraries(improv_anim_bench PRIVATE improv_anim improv_io benchmark::benchmark_main)
