# taylorc_add_model(<target> <model.ode> [DEPENDS <imported.ode>...] [UNROLL_ORDERS <K>...])
#
# Generates the model's C++ kernel at build time with `taylorc emit-cpp` into
# ${CMAKE_BINARY_DIR}/generated/<target>/<stem>.{hpp,cpp} (<stem> is the file
# name without .ode) and builds it as a static library <target>. Consumers
# `#include "<target>/<stem>.hpp"` and call
# taylorc::generated::<model name>::make_kernel<T>(). UNROLL_ORDERS: orders
# for which the double kernel is compiled fully unrolled (small models).
#
# The same file serves this tree and installed packages (taylorcConfig.cmake
# includes it): taylorc::taylorc and taylorc::runtime are aliases here and
# imported targets there.
function(taylorc_add_model target model)
  cmake_parse_arguments(ARG "" "" "DEPENDS;UNROLL_ORDERS" ${ARGN})
  set(unroll "")
  if(ARG_UNROLL_ORDERS)
    list(JOIN ARG_UNROLL_ORDERS "," unroll_list)
    set(unroll --unroll-orders "${unroll_list}")
  endif()
  get_filename_component(model_abs "${model}" ABSOLUTE)
  get_filename_component(stem "${model}" NAME_WE)
  set(out_dir "${CMAKE_BINARY_DIR}/generated/${target}")
  set(deps "${model_abs}")
  foreach(dep IN LISTS ARG_DEPENDS)
    get_filename_component(dep_abs "${dep}" ABSOLUTE)
    list(APPEND deps "${dep_abs}")
  endforeach()
  add_custom_command(
    OUTPUT "${out_dir}/${stem}.hpp" "${out_dir}/${stem}.cpp"
    COMMAND taylorc::taylorc emit-cpp "${model_abs}" -o "${out_dir}" --stem "${stem}" ${unroll}
    DEPENDS taylorc::taylorc ${deps}
    COMMENT "taylorc: generating C++ kernel of ${model}"
    VERBATIM)
  add_library(${target} STATIC "${out_dir}/${stem}.cpp" "${out_dir}/${stem}.hpp")
  target_include_directories(${target} PUBLIC "${CMAKE_BINARY_DIR}/generated")
  target_link_libraries(${target} PUBLIC taylorc::runtime)
  if(ARG_UNROLL_ORDERS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Let GCC unroll the per-coefficient sums completely once the order is a
    # constant (its default limits stop at 16 iterations / 200 insns).
    target_compile_options(${target} PRIVATE --param=max-completely-peel-times=64
                                             --param=max-completely-peeled-insns=8000)
  endif()
endfunction()
