# The installed package (docs/cmake.md): `cmake --install build --prefix P`
# puts the executables in P/bin, the libraries in P/lib, the headers in
# P/include/taylorc (as "runtime/...", "compiler/...", and the umbrella
# <taylorc/taylorc.hpp> in P/include), the shipped models and data in
# P/share/taylorc/models, and the CMake package in P/lib/cmake/taylorc:
# targets taylorc::runtime, taylorc::compiler, taylorc::jit, taylorc::taylorc
# and taylorc_add_model() (generated/TaylorcAddModel.cmake, the same function
# as in this tree).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TAYLORC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/taylorc)
set(TAYLORC_MODELS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/taylorc/models)

# Installed names say whose libraries they are (libtaylorc_runtime.a, ...),
# the exported ones are taylorc::runtime, taylorc::compiler, taylorc::jit.
set_target_properties(runtime PROPERTIES OUTPUT_NAME taylorc_runtime EXPORT_NAME runtime)
set_target_properties(compiler PROPERTIES OUTPUT_NAME taylorc_compiler EXPORT_NAME compiler)
set_target_properties(compiler_llvm PROPERTIES OUTPUT_NAME taylorc_jit EXPORT_NAME jit)
set_target_properties(taylorc PROPERTIES EXPORT_NAME taylorc)
# Position-independent, so that other projects (and python/) can link these
# static libraries into shared objects. -fno-semantic-interposition keeps
# GCC's inlining within a translation unit what it is without -fPIC (these
# are never interposed), so in-tree executables run the same code.
foreach(lib runtime compiler compiler_llvm)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()

install(TARGETS runtime compiler compiler_llvm taylorc
  EXPORT taylorcTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS reentry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers: the whole runtime and compiler, except the LLVM backend's
# internals (they include LLVM's headers); its API is jit_api.hpp.
set(TAYLORC_HEADER_DIR ${CMAKE_INSTALL_INCLUDEDIR}/taylorc)
install(DIRECTORY runtime compiler DESTINATION ${TAYLORC_HEADER_DIR}
  FILES_MATCHING PATTERN "*.hpp"
  REGEX "compiler/backend/llvm(/.*)?$" EXCLUDE)
install(FILES compiler/backend/llvm/jit_api.hpp compiler/backend/llvm/jit_options.hpp
  DESTINATION ${TAYLORC_HEADER_DIR}/compiler/backend/llvm)
install(FILES include/taylorc/taylorc.hpp DESTINATION ${TAYLORC_HEADER_DIR})

install(DIRECTORY models/ DESTINATION ${TAYLORC_MODELS_INSTALL_DIR}
  FILES_MATCHING PATTERN "*.ode" PATTERN "*.csv" PATTERN "*.md")

install(EXPORT taylorcTargets NAMESPACE taylorc:: DESTINATION ${TAYLORC_CMAKE_DIR})
configure_package_config_file(cmake/taylorcConfig.cmake.in ${PROJECT_BINARY_DIR}/taylorcConfig.cmake
  INSTALL_DESTINATION ${TAYLORC_CMAKE_DIR}
  PATH_VARS TAYLORC_MODELS_INSTALL_DIR TAYLORC_HEADER_DIR)
# 0.x: a minor version may break the API, so 0.1 accepts 0.1.* only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/taylorcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/taylorcConfig.cmake ${PROJECT_BINARY_DIR}/taylorcConfigVersion.cmake
  generated/TaylorcAddModel.cmake
  DESTINATION ${TAYLORC_CMAKE_DIR})
