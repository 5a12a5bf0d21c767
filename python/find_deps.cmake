# What the Python module (python/CMakeLists.txt) needs: a Python 3 interpreter that imports
# numpy, its headers (Development.Module) and pybind11's CMake package. Included from the
# top-level CMakeLists.txt before option(EHS_PYTHON), whose default is EHS_PYTHON_FOUND.
# Debian 12: python3-dev, python3-numpy, pybind11-dev (scripts/install-deps.sh).
#
# The interpreter is Python3_EXECUTABLE when given. Otherwise it is the first of
# /usr/bin/python3 (Debian's, which scripts/install-deps.sh provisions with python3-numpy and
# python3-pytest) and `python3` on PATH that imports numpy. Debian's comes first because
# install_pth.sh may lend its numpy to another python3 on PATH (pyenv's, say) through
# ehsctl.pth; that python3 would then import numpy too, but not pytest.
#
# Sets EHS_PYTHON_FOUND, EHS_PYTHON_MISSING (what is missing, as text) and EHS_PYTEST_FOUND.

set(EHS_PYTHON_FOUND OFF)
set(EHS_PYTEST_FOUND OFF)
set(EHS_PYTHON_MISSING "")

function(_ehs_python_imports interpreter module result)
  execute_process(COMMAND "${interpreter}" -c "import ${module}"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(${result} ON PARENT_SCOPE)
  else()
    set(${result} OFF PARENT_SCOPE)
  endif()
endfunction()

if(NOT Python3_EXECUTABLE)
  find_program(_ehs_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS /usr/bin/python3 "${_ehs_path_python3}")
    if(candidate AND EXISTS "${candidate}")
      _ehs_python_imports("${candidate}" numpy has_numpy)
      if(has_numpy)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the ehsctl module")
        break()
      endif()
    endif()
  endforeach()
endif()

if(NOT Python3_EXECUTABLE)
  set(EHS_PYTHON_MISSING "a python3 that imports numpy (Debian: python3-numpy)")
else()
  _ehs_python_imports("${Python3_EXECUTABLE}" numpy has_numpy)
  if(NOT has_numpy)
    set(EHS_PYTHON_MISSING "numpy for ${Python3_EXECUTABLE} (Debian: python3-numpy)")
  else()
    find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
    if(NOT Python3_Development.Module_FOUND)
      set(EHS_PYTHON_MISSING "the headers of ${Python3_EXECUTABLE} (Debian: python3-dev)")
    else()
      # After Python3: pybind11 then uses that interpreter (its FindPython mode).
      find_package(pybind11 2.6 CONFIG QUIET)
      if(NOT pybind11_FOUND)
        set(EHS_PYTHON_MISSING "pybind11's CMake package (Debian: pybind11-dev)")
      else()
        set(EHS_PYTHON_FOUND ON)
        _ehs_python_imports("${Python3_EXECUTABLE}" pytest EHS_PYTEST_FOUND)
      endif()
    endif()
  endif()
endif()

if(NOT EHS_PYTHON_FOUND)
  message(STATUS "ehsctl Python module: EHS_PYTHON defaults to OFF: missing ${EHS_PYTHON_MISSING}")
endif()
