# Generated C++ kernels of the shipped models: target model_<stem> for each,
# and `models` linking them all.
set(TAYLORC_SHIPPED_MODELS example13 kepler pendulum lotka_volterra functions ball)
add_library(models INTERFACE)
foreach(m IN LISTS TAYLORC_SHIPPED_MODELS)
  set(unroll "")
  # The small models also get fully unrolled double kernels at two orders,
  # which the tests compare with the interpreter like the loop form.
  if(m STREQUAL "kepler" OR m STREQUAL "example13")
    set(unroll UNROLL_ORDERS 5 30)
  endif()
  taylorc_add_model(model_${m} ${m}.ode ${unroll})
  target_link_libraries(models INTERFACE model_${m})
endforeach()
