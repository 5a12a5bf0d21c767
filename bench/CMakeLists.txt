# Google Benchmark programs; run them with scripts/bench.sh. These measure, they never assert.
add_executable(ehs_bench bench_closed_loop.cpp)
target_link_libraries(ehs_bench PRIVATE ehs::core benchmark::benchmark)
ehs_set_warnings(ehs_bench)

if(TARGET ehs_c)
  add_executable(ehs_bench_embedding bench_embedding.cpp ${PROJECT_SOURCE_DIR}/tests/fmi/importer.cpp)
  target_include_directories(ehs_bench_embedding PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(ehs_bench_embedding PRIVATE EHS_FMU_DIR="${CMAKE_BINARY_DIR}/fmu")
  target_link_libraries(ehs_bench_embedding PRIVATE ehs::c ehs::core PkgConfig::LIBZIP ${CMAKE_DL_LIBS}
                        benchmark::benchmark)
  add_dependencies(ehs_bench_embedding ehs_fmus)
  ehs_set_warnings(ehs_bench_embedding)
endif()
