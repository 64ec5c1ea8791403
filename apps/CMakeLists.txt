# Applications.
add_executable(taylorc
  taylorc/main.cpp
  taylorc/backend_choice.cpp
  taylorc/overrides.cpp
  taylorc/cmd_inspect.cpp
  taylorc/cmd_jet.cpp
  taylorc/cmd_run.cpp
  taylorc/table_options.cpp
  taylorc/wrt_option.cpp
)
target_link_libraries(taylorc PRIVATE compiler compiler_llvm runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
taylorc_warnings(taylorc)
# The name taylorc_add_model() runs, in this tree and in installed packages.
add_executable(taylorc::taylorc ALIAS taylorc)
add_subdirectory(reentry)
