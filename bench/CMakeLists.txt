# Google Benchmark micro-benchmarks of the model tiers (the per-direction costs that
# `aoas bench` tabulates beside their errors). Run: build/bench/aoas_microbench
find_package(benchmark REQUIRED)
add_executable(aoas_microbench model_bench.cpp)
target_link_libraries(aoas_microbench PRIVATE sky::core benchmark::benchmark sky::warnings)
