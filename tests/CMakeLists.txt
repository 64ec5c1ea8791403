include(GoogleTest)
# Precompiled headers per suite (the headers most of its files include):
# parsing them was ~40 % of a test file's compile (rk_tests: 126 -> 78 s of
# CPU), and the build is the largest part of CI's time budget.
option(TAYLORC_TEST_PCH "Precompile each test suite's common headers" ON)
function(taylorc_test_pch target)
  if(TAYLORC_TEST_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
# One folder per area; each adds its own test executables.
add_subdirectory(frontend)
add_subdirectory(runtime)
add_subdirectory(compiler)
add_subdirectory(llvm)
add_subdirectory(events)
add_subdirectory(tables)
add_subdirectory(horus)
add_subdirectory(gstop)
add_subdirectory(rk)
add_subdirectory(reentry)
add_subdirectory(sensitivity)
add_subdirectory(batch)
# Each folder's tests carry its name as a ctest label (ctest -L llvm):
# `make check-sanitize` runs a subset of the suites by label.
foreach(suite frontend runtime compiler llvm events tables horus gstop rk reentry sensitivity batch)
  set_property(DIRECTORY ${suite} PROPERTY LABELS ${suite})
endforeach()
