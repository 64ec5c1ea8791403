cmake_minimum_required(VERSION 3.25)
project(taylorc VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# GNU extensions: __float128 and its literals.
set(CMAKE_CXX_EXTENSIONS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TAYLORC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAYLORC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TAYLORC_BUILD_PYTHON "Build the Python module taylorc (pybind11, NumPy)" ON)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)

add_subdirectory(runtime)
add_subdirectory(compiler)
add_subdirectory(apps)
# taylorc_add_model(): generates C++ kernels from .ode files at build time.
include(generated/TaylorcAddModel.cmake)
add_subdirectory(models)

if(TAYLORC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The examples, built and run against a staging install (docs/cmake.md).
  add_subdirectory(examples)
endif()
if(TAYLORC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# Install rules and the CMake package for other projects (docs/cmake.md).
include(cmake/Package.cmake)
if(TAYLORC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TAYLORC_FUZZ)
  add_subdirectory(fuzz)
endif()
