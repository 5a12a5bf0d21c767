cmake_minimum_required(VERSION 3.25)
project(ehsctl VERSION 0.1.0 DESCRIPTION "Position control of electro-hydraulic actuators" LANGUAGES CXX)

# Tests, benchmarks and install rules default on only when ehsctl is the top-level project
# (fmt's convention), so that add_subdirectory(ehsctl) in another project stays quiet.
set(EHS_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(EHS_TOP_LEVEL ON)
endif()
option(EHS_BUILD_TESTS "Build the GoogleTest suite" ${EHS_TOP_LEVEL})
option(EHS_BUILD_BENCH "Build the Google Benchmark programs" ${EHS_TOP_LEVEL})
option(EHS_BUILD_APPS "Build the ehsctl program and the io library" ON)
# OFF: the program ehsctl with its own commands only (run, check, reproduce, sweep, bounds,
# montecarlo, compare, controllers, export-c, replay), without Ceres, NLopt, FFTW, Eigen or
# libzip: what the main command (scripts/run.sh) builds. ehsctl-full, the C API and FMUs, the
# tests, the benchmarks and the Python module need it ON.
option(EHS_BUILD_FULL "Build ehsctl-full: identify, excite, tune, benchmark, linearize, frf, fmu" ON)
option(EHS_INSTALL "Generate install rules" ${EHS_TOP_LEVEL})
option(EHS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/warnings.cmake)

# ---------------------------------------------------------------- ehs::core
# Model, control, reference, simulation and analysis. Standard library and header-only
# Boost.Odeint only: no I/O, so that the part a user embeds carries no baggage.
find_package(Boost 1.74 REQUIRED)

# Every source under ehs/core: a new controller or reference is its header/source pair plus
# one line in its registry (ehs/core/control/registry.hpp, ehs/core/reference/registry.hpp),
# with no list here to keep in step. CONFIGURE_DEPENDS re-globs at build time.
file(GLOB_RECURSE EHS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehs/core/*.cpp)
add_library(ehs_core ${EHS_CORE_SOURCES})
add_library(ehs::core ALIAS ehs_core)
target_include_directories(ehs_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_features(ehs_core PUBLIC cxx_std_20)
target_link_libraries(ehs_core PUBLIC Boost::headers)
ehs_set_warnings(ehs_core)
set_target_properties(ehs_core PROPERTIES OUTPUT_NAME ehs_core EXPORT_NAME core)

# ---------------------------------------------------------------- ehs::io and ehsctl
if(EHS_BUILD_APPS)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(tomlplusplus 3.3 REQUIRED)

  add_library(ehs_io
    ehs/io/atomic_file.cpp
    ehs/io/checkpoint.cpp
    ehs/io/output_dir.cpp
    ehs/io/csv_writer.cpp
    ehs/io/summary.cpp
    ehs/io/scenario_schema.cpp
    ehs/io/scenario_file.cpp
    ehs/io/paper_study.cpp
    ehs/io/sweep.cpp
    ehs/io/table.cpp
    ehs/io/run_figure.cpp
    ehs/io/study.cpp
    ehs/io/gnuplot.cpp
    ehs/io/paper_figures.cpp
    ehs/io/reproduce.cpp
    ehs/io/montecarlo.cpp
    ehs/io/mpi_batch.cpp
    ehs/io/streaming_stats.cpp
    ehs/io/compare.cpp
    ehs/io/mat_file.cpp
    ehs/io/export_c.cpp
    ehs/io/replay.cpp
  )
  add_library(ehs::io ALIAS ehs_io)
  find_package(Threads REQUIRED)
  # matio by pkg-config (MAT-file output, ehs/io/mat_file.hpp): its header at build time, the
  # library opened by its soname only when a MAT-file is written (mat_file.cpp says why).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
  find_library(EHS_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${EHS_MATIO_LIBRARY} OUTPUT_VARIABLE _ehs_matio_dynamic
                  RESULT_VARIABLE _ehs_objdump_rc ERROR_QUIET)
  string(REGEX MATCH "SONAME +([^ \n]+)" _ehs_matio_soname_line "${_ehs_matio_dynamic}")
  if(NOT _ehs_objdump_rc EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "cannot read the soname of ${EHS_MATIO_LIBRARY} with '${CMAKE_OBJDUMP} -p'")
  endif()
  set(EHS_MATIO_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "matio's soname, which ehs::io opens")
  target_link_libraries(ehs_io PUBLIC ehs::core fmt::fmt Threads::Threads
                        PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS})
  target_include_directories(ehs_io SYSTEM PRIVATE ${MATIO_INCLUDE_DIRS})
  set_source_files_properties(ehs/io/mat_file.cpp PROPERTIES
                              COMPILE_DEFINITIONS "EHS_MATIO_SONAME=\"${EHS_MATIO_SONAME}\"")
  target_compile_definitions(ehs_io PRIVATE EHS_VERSION="${PROJECT_VERSION}")
  ehs_set_warnings(ehs_io)
  # MPI (Debian's OpenMPI) for batches across ranks (ehs/io/mpi_batch.hpp); without it a batch
  # is one process's threads, and mpirun is refused with how to get MPI.
  # (FindMPI's CXX component: the C API through the C++ compiler; ehsctl enables no C.)
  find_package(MPI QUIET COMPONENTS CXX)
  option(EHS_MPI "Build Monte Carlo batches across MPI ranks" ${MPI_CXX_FOUND})
  if(EHS_MPI)
    find_package(MPI REQUIRED COMPONENTS CXX)
    target_link_libraries(ehs_io PRIVATE MPI::MPI_CXX)
    target_compile_definitions(ehs_io PRIVATE EHS_HAVE_MPI)
  endif()
  set_target_properties(ehs_io PROPERTIES EXPORT_NAME io)

  # ehsctl is two programs built from the same objects (apps/ehsctl/main.cpp says why):
  # `ehsctl` runs the commands that need only ehs::io and ehs::core, and hands every other
  # command line, unchanged, to `ehsctl-full` beside it (exec), which has all the commands and
  # links Ceres, NLopt, libzip and FFTW. So `ehsctl run` does not load and relocate those
  # libraries and their 30-odd dependencies at every start.
  add_library(ehsctl_commands OBJECT
    apps/ehsctl/scenario_options.cpp
    apps/ehsctl/interrupts.cpp
    apps/ehsctl/cmd_run.cpp
    apps/ehsctl/cmd_check.cpp
    apps/ehsctl/cmd_reproduce.cpp
    apps/ehsctl/cmd_sweep.cpp
    apps/ehsctl/cmd_bounds.cpp
    apps/ehsctl/cmd_montecarlo.cpp
    apps/ehsctl/cmd_compare.cpp
    apps/ehsctl/cmd_controllers.cpp
    apps/ehsctl/cmd_export_c.cpp
    apps/ehsctl/cmd_replay.cpp
  )
  target_link_libraries(ehsctl_commands PUBLIC ehs::io ehs::core CLI11::CLI11 fmt::fmt)
  ehs_set_warnings(ehsctl_commands)
  add_executable(ehsctl apps/ehsctl/main.cpp)
  target_link_libraries(ehsctl PRIVATE ehsctl_commands ehs::io ehs::core CLI11::CLI11 fmt::fmt)
  target_compile_definitions(ehsctl PRIVATE EHS_VERSION="${PROJECT_VERSION}" EHS_CTL_DELEGATES)
  ehs_set_warnings(ehsctl)

  if(EHS_MPI)
    # ehsctl hands every launch across MPI ranks to ehsctl-full too, so it takes mpi_batch.cpp
    # built without MPI: its objects come before libehs_io.a's, whose MPI build of the file is
    # then never pulled in, and --as-needed drops the MPI libraries (9 of ehsctl's 17 shared
    # libraries) that ehs::io brings to the link line.
    add_library(ehsctl_serial_batch OBJECT ehs/io/mpi_batch.cpp)
    target_link_libraries(ehsctl_serial_batch PRIVATE ehs::core)
    ehs_set_warnings(ehsctl_serial_batch)
    target_link_libraries(ehsctl PRIVATE ehsctl_serial_batch)
    target_link_options(ehsctl PRIVATE LINKER:--as-needed)
  endif()
  # ehs::core, ehs::io and ehsctl's commands as unity builds (a few sources per compilation,
  # their headers parsed once): the main command's lean build in 1 min 19 s instead of about
  # 2 min 40 s on 2 cores. mpi_batch.cpp stays an object of its own: ehsctl links its serial
  # build in place of libehs_io.a's (above), which works only file by file.
  option(EHS_UNITY_BUILD "Build ehs::core, ehs::io and ehsctl's commands as unity builds" ON)
  if(EHS_UNITY_BUILD)
    set_target_properties(ehs_core ehs_io ehsctl_commands PROPERTIES UNITY_BUILD ON)
    set_source_files_properties(ehs/io/mpi_batch.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endif()

if(EHS_BUILD_APPS AND EHS_BUILD_FULL)
  # The FMUs' interfaces (from the scenario schema) and their packaging, for `ehsctl fmu`.
  # libzip by pkg-config: Debian's CMake package of it also demands its command-line tools.
  pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
  add_library(ehs_fmi ehs/fmi/fmu_model.cpp ehs/fmi/fmu_package.cpp)
  add_library(ehs::fmi ALIAS ehs_fmi)
  target_link_libraries(ehs_fmi PUBLIC ehs::io PRIVATE fmt::fmt PkgConfig::LIBZIP)
  target_compile_definitions(ehs_fmi PRIVATE EHS_VERSION="${PROJECT_VERSION}")
  ehs_set_warnings(ehs_fmi)

  # ---------------------------------------------------------------- ehs::fit
  # Identification of the plant from measured logs (ehs/fit). The only library that links
  # Ceres Solver, so that a user who embeds the controller never links it.
  find_package(Ceres 2.1 REQUIRED)
  file(GLOB EHS_FIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehs/fit/*.cpp)
  add_library(ehs_fit ${EHS_FIT_SOURCES})
  add_library(ehs::fit ALIAS ehs_fit)
  target_link_libraries(ehs_fit PUBLIC ehs::core ehs::io nlohmann_json::nlohmann_json PRIVATE Ceres::ceres fmt::fmt)
  ehs_set_warnings(ehs_fit)
  ehs_jet_sanitizer_options(ehs_fit)
  set_target_properties(ehs_fit PROPERTIES EXPORT_NAME fit)

  # ---------------------------------------------------------------- ehs::tune
  # Gain tuning (ehs/tune, `ehsctl tune`). The only library that links NLopt.
  find_package(NLopt 2.6 REQUIRED)
  file(GLOB EHS_TUNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehs/tune/*.cpp)
  add_library(ehs_tune ${EHS_TUNE_SOURCES})
  add_library(ehs::tune ALIAS ehs_tune)
  target_link_libraries(ehs_tune PUBLIC ehs::core ehs::io
                        PRIVATE ehs_freq NLopt::nlopt fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
  target_compile_definitions(ehs_tune PRIVATE EHS_VERSION="${PROJECT_VERSION}")
  ehs_set_warnings(ehs_tune)
  set_target_properties(ehs_tune PROPERTIES EXPORT_NAME tune)

  add_library(ehsctl_full_commands OBJECT
    apps/ehsctl/cmd_fmu.cpp
    apps/ehsctl/cmd_identify.cpp
    apps/ehsctl/cmd_excite.cpp
    apps/ehsctl/cmd_tune.cpp
    apps/ehsctl/cmd_benchmark.cpp
  )
  target_link_libraries(ehsctl_full_commands PUBLIC ehs::fit ehs::tune ehs::io ehs::core ehs::fmi CLI11::CLI11 fmt::fmt)
  ehs_set_warnings(ehsctl_full_commands)

  add_executable(ehsctl_full apps/ehsctl/main.cpp)
  set_target_properties(ehsctl_full PROPERTIES OUTPUT_NAME ehsctl-full)
  target_link_libraries(ehsctl_full PRIVATE ehsctl_commands ehsctl_full_commands
                        ehs::fit ehs::tune ehs::io ehs::core ehs::fmi CLI11::CLI11 fmt::fmt)
  target_compile_definitions(ehsctl_full PRIVATE EHS_VERSION="${PROJECT_VERSION}")
  ehs_set_warnings(ehsctl_full)
  # Building ehsctl builds the program it hands commands to.
  add_dependencies(ehsctl ehsctl_full)

  # ---------------------------------------------------------------- ehs::freq
  # Frequency-domain analysis (ehs/freq): the eigenvalues and Bode of `ehsctl linearize`'s models
  # (Eigen, header-only) and the spectral estimates of `ehsctl frf` (FFTW by pkg-config). The
  # only library that links FFTW; ehs::core stays without either.
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
  file(GLOB EHS_FREQ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehs/freq/*.cpp)
  add_library(ehs_freq ${EHS_FREQ_SOURCES})
  add_library(ehs::freq ALIAS ehs_freq)
  target_link_libraries(ehs_freq PUBLIC ehs::core ehs::io
                        PRIVATE Eigen3::Eigen PkgConfig::FFTW3 fmt::fmt nlohmann_json::nlohmann_json)
  ehs_set_warnings(ehs_freq)
  set_target_properties(ehs_freq PROPERTIES EXPORT_NAME freq)
  target_sources(ehsctl_full_commands PRIVATE apps/ehsctl/cmd_linearize.cpp apps/ehsctl/cmd_frf.cpp)
  target_link_libraries(ehsctl_full_commands PUBLIC ehs::freq)
  target_link_libraries(ehsctl_full PRIVATE ehs::freq)

  # The C API (libehs) and the FMI 2.0 FMUs: cmake/embed.cmake, docs/embedding.md.
  option(EHS_BUILD_EMBED "Build the C API library and the FMUs" ON)
  if(EHS_BUILD_EMBED)
    include(cmake/embed.cmake)
  endif()
endif()

if(NOT EHS_BUILD_FULL)
  message(STATUS "EHS_BUILD_FULL=OFF: ehsctl and its own commands only; no ehsctl-full, C API, "
                 "FMUs, tests, benchmarks or Python module")
endif()

if(EHS_BUILD_TESTS AND EHS_BUILD_FULL)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---------------------------------------------------------------- the Python module
# `import ehsctl` over ehs::core and ehs::io (python/, docs/python.md). On by default when a
# python3 with numpy, its headers and pybind11 are found (python/find_deps.cmake says what not).
if(EHS_BUILD_APPS AND EHS_BUILD_FULL)
  if(NOT (DEFINED CACHE{EHS_PYTHON} AND NOT EHS_PYTHON))
    include(python/find_deps.cmake)
  endif()
  option(EHS_PYTHON "Build the Python module ehsctl (pybind11)" ${EHS_PYTHON_FOUND})
  if(EHS_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(EHS_BUILD_BENCH AND EHS_BUILD_FULL)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

if(EHS_INSTALL)
  include(cmake/install.cmake)
endif()
