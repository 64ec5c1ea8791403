# Warnings for our own targets only (generated and third-party code excluded).
function(taylorc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  # GCC 12 reports -Wrestrict false positives inside libstdc++'s
  # std::string concatenation at -O2/-O3 (GCC bug 105329); our code has no
  # restrict-qualified pointers, so the check says nothing about it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()
