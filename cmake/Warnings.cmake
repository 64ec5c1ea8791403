# Warnings for our own targets only (generated and third-party code excluded).
function(taylorc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-pedantic)
endfunction()
