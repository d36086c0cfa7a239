# `aoas bench`: the measurement runs behind the README's figures and docs/performance.md, as a
# library of their own above sky_core and export: the model tiers against the reference, auto,
# the cloud tiers and the cloud reference (bench.cpp), whole exports (export_bench.cpp) and the
# charts `aoas bench --plot` draws (plot.cpp).
add_library(aoas_bench
  src/bench.cpp
  src/export_bench.cpp
  src/plot.cpp
)
add_library(sky::bench ALIAS aoas_bench)
target_include_directories(aoas_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aoas_bench PUBLIC sky::core sky::export PRIVATE PkgConfig::EPOXY sky::warnings)

# Google Benchmark micro-benchmarks of the model tiers (the per-direction costs that
# `aoas bench` tabulates beside their errors). Run: build/bench/aoas_microbench
find_package(benchmark REQUIRED)
add_executable(aoas_microbench model_bench.cpp)
target_link_libraries(aoas_microbench PRIVATE sky::core benchmark::benchmark sky::warnings)
