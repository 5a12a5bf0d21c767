# Google Benchmark programs; run them with scripts/bench.sh. These measure, they never assert.
add_executable(ehs_bench bench_closed_loop.cpp)
target_link_libraries(ehs_bench PRIVATE ehs::core benchmark::benchmark)
ehs_set_warnings(ehs_bench)
