# Google Benchmark programs; run them with scripts/bench.sh. These measure, they never assert.
add_executable(ehs_bench bench_closed_loop.cpp)
target_link_libraries(ehs_bench PRIVATE ehs::core benchmark::benchmark)
ehs_set_warnings(ehs_bench)

# timeseries.csv's writer (rows/s) and the shortest double formatting it rests on.
if(TARGET ehs::io)
  add_executable(ehs_bench_csv bench_csv.cpp)
  target_link_libraries(ehs_bench_csv PRIVATE ehs::io benchmark::benchmark)
  ehs_set_warnings(ehs_bench_csv)
endif()

if(TARGET ehs_c)
  add_executable(ehs_bench_embedding bench_embedding.cpp ${PROJECT_SOURCE_DIR}/tests/fmi/importer.cpp)
  target_include_directories(ehs_bench_embedding PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(ehs_bench_embedding PRIVATE EHS_FMU_DIR="${CMAKE_BINARY_DIR}/fmu")
  target_link_libraries(ehs_bench_embedding PRIVATE ehs::c ehs::core PkgConfig::LIBZIP ${CMAKE_DL_LIBS}
                        benchmark::benchmark)
  add_dependencies(ehs_bench_embedding ehs_fmus)
  ehs_set_warnings(ehs_bench_embedding)
endif()

# Library integrators (Boost.Odeint's rosenbrock4, SUNDIALS CVODE and ARKODE) beside ehsctl's own
# on the paper run: bench/integrator_libraries.sh. Needs SUNDIALS (Debian: libsundials-dev, which
# ships no pkg-config files; its CMake package also pulls in MPI, PETSc and more, so the five
# libraries are found directly).
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h)
set(_ehs_sundials_found ${SUNDIALS_INCLUDE_DIR})
set(_ehs_sundials_libs "")
foreach(_lib sundials_cvode sundials_arkode sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense)
  find_library(SUNDIALS_${_lib}_LIBRARY ${_lib})
  if(SUNDIALS_${_lib}_LIBRARY)
    list(APPEND _ehs_sundials_libs ${SUNDIALS_${_lib}_LIBRARY})
  else()
    set(_ehs_sundials_found FALSE)
  endif()
endforeach()
if(_ehs_sundials_found)
  # The file's rosenbrock4 part again, as C++17: Boost 1.74's uBLAS (rosenbrock4's vectors) does
  # not compile as C++20 (the file's header says more).
  add_library(ehs_integrator_libraries_rosenbrock4 OBJECT bench_integrator_libraries.cpp)
  target_compile_definitions(ehs_integrator_libraries_rosenbrock4 PRIVATE EHS_ROSENBROCK4_PART)
  set_target_properties(ehs_integrator_libraries_rosenbrock4 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(ehs_integrator_libraries_rosenbrock4 PRIVATE Boost::headers)
  ehs_set_warnings(ehs_integrator_libraries_rosenbrock4)

  add_executable(ehs_integrator_libraries bench_integrator_libraries.cpp)
  target_include_directories(ehs_integrator_libraries SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
  target_link_libraries(ehs_integrator_libraries PRIVATE ehs::core ehs_integrator_libraries_rosenbrock4
                        ${_ehs_sundials_libs})
  ehs_set_warnings(ehs_integrator_libraries)
else()
  message(STATUS "SUNDIALS (cvode, arkode, nvecserial, sunlinsoldense, sunmatrixdense) not found: "
                 "bench/ehs_integrator_libraries is not built (Debian: apt-get install libsundials-dev)")
endif()

# The paper's window errors under Simulink's ode45 defaults (docs/reproduction.md): a study.
add_executable(ehs_simulink_ode45 simulink_ode45.cpp)
target_include_directories(ehs_simulink_ode45 PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ehs_simulink_ode45 PRIVATE ehs::core)
ehs_set_warnings(ehs_simulink_ode45)

# ehsctl tune's cost: 400 candidates of the paper scenario (docs/tuning.md).
if(TARGET ehs::tune)
  add_executable(ehs_bench_tune bench_tune.cpp)
  target_link_libraries(ehs_bench_tune PRIVATE ehs::tune ehs::core benchmark::benchmark)
  ehs_set_warnings(ehs_bench_tune)
endif()

# Would Monte Carlo runs pay batched across SIMD lanes? Lock-step step counts (docs/performance.md).
add_executable(ehs_lockstep_steps lockstep_steps.cpp)
target_link_libraries(ehs_lockstep_steps PRIVATE ehs::core)
ehs_set_warnings(ehs_lockstep_steps)
