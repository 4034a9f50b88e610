# Benchmarks (Google Benchmark). Figures and dates go in bench/README.md.
add_executable(improv_bench
  check_bench.cpp
  noise_bench.cpp
)
target_link_libraries(improv_bench PRIVATE improv_lang improv_signal benchmark::benchmark_main)
