include(GoogleTest)
# One folder per area; each adds its own test executables.
add_subdirectory(frontend)
add_subdirectory(runtime)
add_subdirectory(compiler)
