# Generated C++ kernels of the shipped models: target model_<stem> for each,
# and `models` linking them all.
set(TAYLORC_SHIPPED_MODELS example13 kepler pendulum lotka_volterra functions ball)
add_library(models INTERFACE)
foreach(m IN LISTS TAYLORC_SHIPPED_MODELS)
  taylorc_add_model(model_${m} ${m}.ode)
  target_link_libraries(models INTERFACE model_${m})
endforeach()
