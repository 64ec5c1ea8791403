include(GoogleTest)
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
