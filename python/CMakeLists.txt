# The Python module `ehsctl` (docs/python.md): pybind11 bindings over ehs::core and ehs::io,
# built as build/<preset>/python/ehsctl.<abi>.so. PYTHONPATH=build/release/python imports it;
# pip installs it (pyproject.toml, python/build_backend.py: this CMake build, then a wheel);
# scripts/build.sh writes an ehsctl.pth into an active virtual environment (python/install_pth.sh).
if(NOT EHS_PYTHON_FOUND)
  message(FATAL_ERROR "EHS_PYTHON is ON but ${EHS_PYTHON_MISSING} is missing; install it "
                      "(scripts/install-deps.sh) or configure with -DEHS_PYTHON=OFF")
endif()
if(NOT TARGET ehs::io)
  message(FATAL_ERROR "EHS_PYTHON needs the io library: configure with EHS_BUILD_APPS=ON")
endif()

# The module is a shared object, so the static libraries linked into it must be PIC.
set_target_properties(ehs_core ehs_io ehs_tune ehs_freq ehs_fit ehs_fmi PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(ehsctl_python MODULE NO_EXTRAS  # no LTO: the work is in ehs::core
  ehsctl_module.cpp
  common.cpp
  run_command.cpp
  sweep_command.cpp
  tune_command.cpp
  benchmark_command.cpp
  linearize_command.cpp
  bounds_command.cpp
  identify_command.cpp
  fmu_command.cpp
  frf_command.cpp
  study_command.cpp
  montecarlo_command.cpp
  catalogue.cpp
  scenario_handle.cpp
  python_values.cpp
)
set_target_properties(ehsctl_python PROPERTIES
  OUTPUT_NAME ehsctl
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(ehsctl_python PRIVATE ehs::tune ehs::freq ehs::fit ehs::fmi ehs::io ehs::core)
# ehsctl.fmu() packs these binaries (beside the module in a wheel, lib/ehsctl/fmu in the tree).
if(TARGET ehs_fmu_controller)
  add_dependencies(ehsctl_python ehs_fmu_controller ehs_fmu_plant ehs_fmu_reference)
endif()
target_compile_definitions(ehsctl_python PRIVATE EHS_VERSION="${PROJECT_VERSION}")
ehs_set_warnings(ehsctl_python)

# pytest over the built module (tests/python/), with the other tests. It drives the ehsctl
# program of the same build to compare the two.
if(EHS_BUILD_TESTS)
  set(_ehs_pytest_env
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
      "EHSCTL_CLI=$<TARGET_FILE:ehsctl>"
      "PYTHONDONTWRITEBYTECODE=1")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    # An ASan-built module in an uninstrumented python3: the runtime must be loaded first, and
    # libstdc++ with it (else ASan cannot intercept a C++ throw); what the interpreter still
    # holds at exit is not a leak of ours.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _ehs_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                    OUTPUT_VARIABLE _ehs_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _ehs_pytest_env "LD_PRELOAD=${_ehs_libasan} ${_ehs_libstdcxx}"
                                "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1")
  endif()
  if(EHS_PYTEST_FOUND)
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/tests/python)
  else()
    # Reported as "Skipped" (exit 77), not as a pass.
    add_test(NAME python.pytest
             COMMAND ${CMAKE_COMMAND} -E echo "pytest not found for ${Python3_EXECUTABLE} (Debian: python3-pytest)")
    set_tests_properties(python.pytest PROPERTIES SKIP_REGULAR_EXPRESSION "pytest not found")
  endif()
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "${_ehs_pytest_env}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    TIMEOUT 900)
  # The standard install route (pyproject.toml, python/build_backend.py), offline: pip install
  # of the source tree into a scratch venv, reusing this build tree (only the incremental build
  # runs), then `import ehsctl` from the venv gives the program's numbers, and pip wheel.
  # Skipped (exit 77) without venv or pip, and in a sanitizer build (see LD_PRELOAD above).
  set(_ehs_install_test_mode "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(_ehs_install_test_mode "sanitized")
  endif()
  add_test(NAME python.pip_install
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/python/install_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR} ${Python3_EXECUTABLE} $<TARGET_FILE:ehsctl> ${_ehs_install_test_mode})
  set_tests_properties(python.pip_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  # examples/paper.ipynb run headless (jupyter-nbconvert --execute): reproduce, overlay, a Monte
  # Carlo as a DataFrame, a tuning and a controller written in Python. Skipped as above.
  add_test(NAME python.notebook
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/python/notebook_test.sh ${PROJECT_SOURCE_DIR} ${_ehs_install_test_mode})
  set_tests_properties(python.notebook PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  # The property test over the scenario space: 300 seeded random scenarios through the program
  # and the module (scripts/property.sh runs thousands).
  add_test(NAME property.scenarios
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/property/property_test.py
                   $<TARGET_FILE:ehsctl> --cases 300 --seed 1)
  set_tests_properties(property.scenarios PROPERTIES
    ENVIRONMENT "${_ehs_pytest_env}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    TIMEOUT 900)
  # The same for the commands that face a rig: excite, identify (on damaged logs), frf and
  # linearize, each result checked or refused with nothing written: 20 cases of each, 8 under
  # the sanitizers, where the 20 took 25 times as long (424 s against 17 s). They look for
  # memory errors on the same paths; the release build covers the 20.
  set(_ehs_rig_cases 20)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(_ehs_rig_cases 8)
  endif()
  if(TARGET ehs::fit AND TARGET ehs::freq)
    add_test(NAME property.rig_commands
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/property/rig_commands_test.py
                     $<TARGET_FILE:ehsctl> --cases ${_ehs_rig_cases} --seed 1)
    set_tests_properties(property.rig_commands PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" TIMEOUT 900)
  endif()
endif()
