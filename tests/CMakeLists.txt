include(GoogleTest)
# One folder per area; each adds its own test executables.
add_subdirectory(frontend)
add_subdirectory(runtime)
add_subdirectory(compiler)
add_subdirectory(llvm)
add_subdirectory(events)
add_subdirectory(tables)
add_subdirectory(horus)
