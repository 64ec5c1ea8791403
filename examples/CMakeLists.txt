# The examples, run as tests against what the package installs:
#   package_staging_install  cmake --install into build/staging
#   cmake_consumer           examples/cmake-consumer configured with
#                            find_package(taylorc) from build/staging, built, run
# (the Python example is registered in python/tests).
set(TAYLORC_STAGING ${PROJECT_BINARY_DIR}/staging)
add_test(NAME package_staging_install COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${TAYLORC_STAGING})
set_tests_properties(package_staging_install PROPERTIES FIXTURES_SETUP taylorc_staging LABELS package)

add_test(NAME cmake_consumer
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/cmake-consumer
          ${CMAKE_CURRENT_BINARY_DIR}/cmake-consumer
          --build-generator ${CMAKE_GENERATOR} --build-noclean
          --build-options -DCMAKE_PREFIX_PATH=${TAYLORC_STAGING} -DCMAKE_BUILD_TYPE=Release
                          -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                          -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                          # the flags the libraries were built with (sanitizers, if any)
                          "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          --test-command ${CMAKE_CURRENT_BINARY_DIR}/cmake-consumer/consumer)
set_tests_properties(cmake_consumer PROPERTIES FIXTURES_REQUIRED taylorc_staging LABELS package
                                               ENVIRONMENT TAYLORC_CACHE=off)
