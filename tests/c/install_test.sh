#!/usr/bin/env bash
# The installed package as another project uses it: cmake --install into a temporary prefix,
# then a project of its own that find_package(ehsctl)s, links ehs::c (the C example) and
# ehs::io, builds and runs; and the installed ehsctl finds the FMU binaries.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/../cli/lib.sh"
build=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check "cmake --install into a fresh prefix" bash -c "cmake --install '$build' --prefix '$tmp/prefix' >'$tmp/install.log' 2>&1"
mkdir -p "$tmp/consumer"
cat > "$tmp/consumer/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(consumer C CXX)
find_package(ehsctl REQUIRED)
add_executable(c_user $src/examples/c/closed_loop.c)
target_link_libraries(c_user PRIVATE ehs::c m)
add_executable(io_user io_user.cpp)
target_link_libraries(io_user PRIVATE ehs::io)
CMAKE
cat > "$tmp/consumer/io_user.cpp" <<'CPP'
#include "ehs/io/scenario_file.hpp"
int main() { return ehs::io::builtin_scenario().plant.mass_kg == 3.0 ? 0 : 1; }
CPP
check "a consumer configures with find_package(ehsctl)" bash -c \
  "cmake -S '$tmp/consumer' -B '$tmp/consumer/build' -DCMAKE_PREFIX_PATH='$tmp/prefix' >'$tmp/cfg.log' 2>&1 || { cat '$tmp/cfg.log'; false; }"
check "it builds against ehs::c and ehs::io" bash -c "cmake --build '$tmp/consumer/build' >'$tmp/build.log' 2>&1 || { tail -20 '$tmp/build.log'; false; }"
check "the C example runs against the installed libehs.so.0" bash -c \
  "cd '$tmp' && '$tmp/consumer/build/c_user' '' '$tmp/c.csv' >/dev/null && [[ \$(wc -l < '$tmp/c.csv') == 40002 ]]"
check "ehs::io links and reads the built-in scenario" "$tmp/consumer/build/io_user"
check "the installed ehsctl fmu finds its binaries in prefix/lib/ehsctl/fmu" bash -c \
  "'$tmp/prefix/bin/ehsctl' fmu --out '$tmp/fmu' -q && [[ -f '$tmp/fmu/ehs_reference.fmu' ]]"
finish install
