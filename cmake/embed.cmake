# The embeddable builds: the C API (libehs.so with a versioned SONAME, and libehs.a) and the
# FMI 2.0 Co-Simulation FMUs' binaries. Both carry the model, the controllers and the scenario
# reader compiled once more for embedding: position-independent, hidden visibility, with fmt
# and toml++ header-only, so that nothing beyond the C/C++ runtime and libm is needed at run
# time and only the ehs_ (or fmi2) functions are exported.
enable_language(C)

# Everything of the core but the scenario runner (ehs/core/sim/run.cpp: every loop for every
# plant and controller, which the C API and the FMUs do not call) and what runs scenarios
# through it (sim/theorem_run.cpp, for `ehsctl bounds`).
set(EHS_EMBED_CORE_SOURCES ${EHS_CORE_SOURCES})
list(FILTER EHS_EMBED_CORE_SOURCES EXCLUDE REGEX "/ehs/core/sim/(run|theorem_run)\\.cpp$")
set(EHS_EMBED_SOURCES
  ${EHS_EMBED_CORE_SOURCES}
  ${CMAKE_CURRENT_SOURCE_DIR}/ehs/io/scenario_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ehs/io/scenario_schema.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ehs/c/ehs_api.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ehs/c/handle_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ehs/fmi/fmu_model.cpp)

add_library(ehs_embed_objects OBJECT ${EHS_EMBED_SOURCES})
target_include_directories(ehs_embed_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ehs_embed_objects PUBLIC cxx_std_20)
get_target_property(_toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(ehs_embed_objects SYSTEM PRIVATE ${_toml_includes})
target_link_libraries(ehs_embed_objects PUBLIC Boost::headers fmt::fmt-header-only
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(ehs_embed_objects PUBLIC EHS_VERSION="${PROJECT_VERSION}" PRIVATE TOML_HEADER_ONLY=1)
set_target_properties(ehs_embed_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
ehs_set_warnings(ehs_embed_objects)

# ---- libehs: the C API
add_library(ehs_c SHARED $<TARGET_OBJECTS:ehs_embed_objects>)
add_library(ehs::c ALIAS ehs_c)
target_include_directories(ehs_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_options(ehs_c PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/ehs/c/libehs.map -Wl,--no-undefined)
set_target_properties(ehs_c PROPERTIES OUTPUT_NAME ehs VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehs/c/libehs.map EXPORT_NAME c)

# The static variant: the same objects; a C program links it with -lstdc++ -lm.
add_library(ehs_c_static STATIC $<TARGET_OBJECTS:ehs_embed_objects>)
add_library(ehs::c_static ALIAS ehs_c_static)
target_include_directories(ehs_c_static PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
set_target_properties(ehs_c_static PROPERTIES OUTPUT_NAME ehs EXPORT_NAME c_static)

# ---- the FMUs' binaries: binaries/linux64/<model>.so inside each .fmu. The C++ runtime is
# linked statically unless sanitizing (the sanitizers' runtime must own it).
option(EHS_FMU_STATIC_RUNTIME "Link libstdc++ and libgcc into the FMU binaries" ON)
set(EHS_FMU_BINARY_DIR ${CMAKE_BINARY_DIR}/lib/ehsctl/fmu)
set(_kind_controller 0)
set(_kind_plant 1)
set(_kind_reference 2)
foreach(_model controller plant reference)
  set(_target ehs_fmu_${_model})
  add_library(${_target} MODULE ${CMAKE_CURRENT_SOURCE_DIR}/ehs/fmi/fmu.cpp $<TARGET_OBJECTS:ehs_embed_objects>)
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_target} PRIVATE Boost::headers fmt::fmt-header-only)
  target_compile_features(${_target} PRIVATE cxx_std_20)
  target_compile_definitions(${_target} PRIVATE EHS_FMU_KIND=${_kind_${_model}} EHS_VERSION="${PROJECT_VERSION}")
  target_link_options(${_target} PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/ehs/fmi/fmi2.map
                      -Wl,--no-undefined)
  if(EHS_FMU_STATIC_RUNTIME)
    target_link_options(${_target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  set_target_properties(${_target} PROPERTIES OUTPUT_NAME ehs_${_model} PREFIX "" POSITION_INDEPENDENT_CODE ON
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${EHS_FMU_BINARY_DIR})
  ehs_set_warnings(${_target})
endforeach()

# ---- the paper's FMUs in the build tree (build/<preset>/fmu), made by `ehsctl fmu`
set(EHS_FMU_DIR ${CMAKE_BINARY_DIR}/fmu)
add_custom_command(
  OUTPUT ${EHS_FMU_DIR}/ehs_controller.fmu ${EHS_FMU_DIR}/ehs_plant.fmu ${EHS_FMU_DIR}/ehs_reference.fmu
  COMMAND ehsctl fmu ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.toml --out ${EHS_FMU_DIR} --binaries ${EHS_FMU_BINARY_DIR} --quiet
  DEPENDS ehsctl ehs_fmu_controller ehs_fmu_plant ehs_fmu_reference ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.toml
  COMMENT "The paper's FMUs: fmu/ehs_controller.fmu, ehs_plant.fmu and ehs_reference.fmu"
  VERBATIM)
add_custom_target(ehs_fmus ALL DEPENDS ${EHS_FMU_DIR}/ehs_controller.fmu ${EHS_FMU_DIR}/ehs_plant.fmu ${EHS_FMU_DIR}/ehs_reference.fmu)

# ---- examples/c/closed_loop.c: the paper's study in C through libehs, strict C99
add_executable(ehs_closed_loop_c ${CMAKE_CURRENT_SOURCE_DIR}/examples/c/closed_loop.c)
target_link_libraries(ehs_closed_loop_c PRIVATE ehs::c m)
set_target_properties(ehs_closed_loop_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      OUTPUT_NAME closed_loop RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
target_compile_options(ehs_closed_loop_c PRIVATE -Wall -Wextra -pedantic -Werror)

# ---- examples/fmu/cosimulate.cpp: a co-simulation master of the three FMUs, through the FMI
# calls alone (the tests' importer: unzip, modelDescription.xml, dlopen), for docs/workflow.md.
add_executable(ehs_cosimulate ${CMAKE_CURRENT_SOURCE_DIR}/examples/fmu/cosimulate.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/tests/fmi/importer.cpp)
target_include_directories(ehs_cosimulate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/fmi ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehs_cosimulate PRIVATE PkgConfig::LIBZIP ${CMAKE_DL_LIBS})
set_target_properties(ehs_cosimulate PROPERTIES OUTPUT_NAME cosimulate RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
ehs_set_warnings(ehs_cosimulate)
