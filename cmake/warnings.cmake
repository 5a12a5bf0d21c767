# The strict warning set of STYLE.md, applied per target so that third-party headers
# (found under /usr/include, hence system headers) stay out of it.
function(ehs_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
      -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wnull-dereference
      -Wdouble-promotion -Wimplicit-fallthrough)
    if(EHS_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

# Under AddressSanitizer and UndefinedBehaviorSanitizer together (the asan-ubsan preset), the
# automatic derivatives' arithmetic (ceres::Jet: a value and its gradient, a temporary per
# operation) runs 15x slower with ASan's use-after-scope poisoning than without it: 3.09 s
# against 0.20 s for 2e6 Jet<double, 16> steps at -O1, against 0.31 s for ASan alone and 0.17 s
# for UBSan alone (measured 2026-12-25). Identification spends nearly all its time there, so
# the code that instantiates Jets (ehs::fit and its tests) is built without that one check;
# everything else keeps it, and ehs::fit keeps every other check of both sanitizers.
function(ehs_jet_sanitizer_options target)
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=[^ ]*address" AND CMAKE_CXX_FLAGS MATCHES "sanitize=[^ ]*undefined")
    target_compile_options(${target} PRIVATE -fno-sanitize-address-use-after-scope)
  endif()
endfunction()
