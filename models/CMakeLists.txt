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

# The HORUS reentry models (the reentry application's `--backend cpp`).
file(GLOB TAYLORC_HORUS_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/horus/*.ode)
taylorc_add_model(model_horus horus.ode DEPENDS ${TAYLORC_HORUS_PARTS})
taylorc_add_model(model_horus_wind horus_wind.ode DEPENDS ${TAYLORC_HORUS_PARTS})
# The same no-wind physics in Earth-fixed Cartesian states (the paper's RKF
# states without wind).
taylorc_add_model(model_horus_cartesian horus_cartesian.ode DEPENDS ${TAYLORC_HORUS_PARTS})
