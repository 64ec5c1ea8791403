# The Python module `taylorc` (docs/python.md): pybind11 and NumPy from
# Debian (pybind11-dev, python3-numpy). Built into build/python/taylorc
# (PYTHONPATH=build/python), installed into <prefix>/lib/python3.X/site-packages.
#
# Debian's interpreter, which has python3-numpy and python3-pytest, and not
# whatever python3 comes first on PATH (pyenv, a virtualenv).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

include(GNUInstallDirs)  # CMAKE_INSTALL_DATADIR: the installed models
set(TAYLORC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(TAYLORC_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "where cmake --install puts the Python package taylorc (relative to the prefix)")

# NO_EXTRAS: no LTO (a slow serial link for nothing: the libraries are not
# LTO objects); hidden visibility stays.
pybind11_add_module(taylorc_python MODULE NO_EXTRAS
  src/module.cpp
  src/conversions.cpp
  src/model_binding.cpp
  src/integrator_binding.cpp
  src/reentry_binding.cpp
)
target_link_libraries(taylorc_python PRIVATE compiler compiler_llvm runtime reentry_lib)
set_target_properties(taylorc_python PROPERTIES OUTPUT_NAME _taylorc LIBRARY_OUTPUT_DIRECTORY ${TAYLORC_PYTHON_DIR}/taylorc)
taylorc_warnings(taylorc_python)
# The static libraries linked into the module must be position-independent
# (runtime, compiler and the JIT are, see cmake/Package.cmake).
foreach(lib reentry_lib model_horus model_horus_wind model_horus_cartesian)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()

# The pure-Python part, copied next to the extension at build time.
set(TAYLORC_PY_SOURCES __init__.py reentry.py)
set(copied "")
foreach(f IN LISTS TAYLORC_PY_SOURCES)
  add_custom_command(OUTPUT ${TAYLORC_PYTHON_DIR}/taylorc/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/taylorc/${f} ${TAYLORC_PYTHON_DIR}/taylorc/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/taylorc/${f}
    VERBATIM)
  list(APPEND copied ${TAYLORC_PYTHON_DIR}/taylorc/${f})
endforeach()
# Where the shipped models are: the source tree's for build/python, the
# prefix's share/taylorc/models (relative to the package) when installed.
set(TAYLORC_PY_MODELS_DIR "${PROJECT_SOURCE_DIR}/models")
set(TAYLORC_PY_MODELS_RELATIVE "")
configure_file(taylorc/_paths.py.in ${TAYLORC_PYTHON_DIR}/taylorc/_paths.py @ONLY)
file(RELATIVE_PATH TAYLORC_PY_MODELS_RELATIVE "/prefix/${TAYLORC_PYTHON_INSTALL_DIR}/taylorc"
     "/prefix/${CMAKE_INSTALL_DATADIR}/taylorc/models")
set(TAYLORC_PY_MODELS_DIR "")
configure_file(taylorc/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)
add_custom_target(taylorc_python_files ALL DEPENDS ${copied})
add_dependencies(taylorc_python taylorc_python_files)

install(TARGETS taylorc_python LIBRARY DESTINATION ${TAYLORC_PYTHON_INSTALL_DIR}/taylorc)
foreach(f IN LISTS TAYLORC_PY_SOURCES)
  install(FILES taylorc/${f} DESTINATION ${TAYLORC_PYTHON_INSTALL_DIR}/taylorc)
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py DESTINATION ${TAYLORC_PYTHON_INSTALL_DIR}/taylorc)

if(TAYLORC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
