# taylorc run --wrt: the JSON "sensitivities" against the bouncing ball's
# closed form, and one-line errors with exit 2 (run by ctest: cmake -P).
#   -DTAYLORC=<taylorc binary> -DMODEL=<tests/sensitivity/data/ball_apex.ode>
# and a table's knot values (--wrt f[k], the table from points).
function(fail what)
  message(FATAL_ERROR "sensitivity cli test: ${what}")
endfunction()

execute_process(COMMAND ${TAYLORC} run ${MODEL} --t-end 10 --wrt h,e --json --backend interp
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT (rc EQUAL 0))
  fail("run failed (${rc}): ${err}")
endif()
# Apex height H = e^2 (v0^2 + 2 g h0) / (2 g): dH/dh0 = e^2 = 0.64,
# dH/de = e (v0^2 + 2 g h0) / g = 16.0815...; the apex time's dT/de = vi / g.
string(JSON dh GET "${out}" sensitivities h h)
string(JSON de GET "${out}" sensitivities h e)
string(JSON dte GET "${out}" sensitivities t e)
foreach(pair "dh;0.6400000000000" "de;16.081549439347604" "dte;1.431477242123707")
  list(GET pair 0 name)
  list(GET pair 1 expected)
  string(SUBSTRING "${${name}}" 0 10 got)
  string(SUBSTRING "${expected}" 0 10 want)
  if(NOT (got STREQUAL want))
    fail("${name} = ${${name}}, expected ${expected}")
  endif()
endforeach()
string(JSON n_state LENGTH "${out}" state)
if(NOT (n_state EQUAL 2))
  fail("\"state\" should list the model's 2 states, not the sensitivities (${n_state})")
endif()

foreach(case "nope;unknown name 'nope'" "g,g;'g' is requested twice" "h[0];'h[0]': state 'h' is not an array")
  list(GET case 0 wrt)
  list(GET case 1 message)
  execute_process(COMMAND ${TAYLORC} run ${MODEL} --t-end 1 --wrt ${wrt}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT (rc EQUAL 2))
    fail("--wrt ${wrt}: exit ${rc}, expected 2")
  endif()
  string(FIND "${err}" "taylorc: error: --wrt: ${message}" at)
  if(at LESS 0)
    fail("--wrt ${wrt}: '${err}'")
  endif()
endforeach()

# Knot values: x(2) = int_0^2 f, f linear through (0, 1), (1, 3), (2, 2):
# dx/dy_0 = 0.5, dx/dy_1 = 1 (the hat functions' integrals).
get_filename_component(data ${MODEL} DIRECTORY)
execute_process(COMMAND ${TAYLORC} run ${data}/knot_table.ode --t-end 2 --wrt f[0],f[1] --linear
                        f=${data}/knot_points.csv --json --backend interp
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT (rc EQUAL 0))
  fail("knot run failed (${rc}): ${err}")
endif()
string(JSON d0 GET "${out}" sensitivities x "f[0]")
string(JSON d1 GET "${out}" sensitivities x "f[1]")
# (to 1e-9: the integration's rounding)
if(NOT (d0 MATCHES "^(0\\.5(0000000[0-9]*)?|0\\.4999999[0-9]*)$"))
  fail("dx/df[0] = ${d0}, expected 0.5")
endif()
if(NOT (d1 MATCHES "^(1(\\.0+|\\.0000000[0-9]*)?|0\\.9999999[0-9]*)$"))
  fail("dx/df[1] = ${d1}, expected 1")
endif()
execute_process(COMMAND ${TAYLORC} run ${data}/knot_table.ode --t-end 2 --wrt f[3] --linear f=${data}/knot_points.csv
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT (rc EQUAL 2) OR NOT ("${err}" MATCHES "is made from T's points"))
  fail("--wrt f[3] with 3 points: exit ${rc}, '${err}'")
endif()

# --grid with --json: S on the grid; before the impact (t = 1.33 s) the
# free fall gives dh/dh0 = 1 and dh/de = 0 exactly.
execute_process(COMMAND ${TAYLORC} run ${MODEL} --t-end 10 --wrt h,e --json --grid 0.5 --backend interp
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT (rc EQUAL 0))
  fail("grid run failed (${rc}): ${err}")
endif()
string(JSON t2 GET "${out}" grid 2 t)
string(JSON hh GET "${out}" grid 2 sensitivities h h)
string(JSON he GET "${out}" grid 2 sensitivities h e)
if(NOT (t2 MATCHES "^1(\\.0+)?$") OR NOT (hh MATCHES "^1(\\.0+)?$") OR NOT (he MATCHES "^0(\\.0+)?$"))
  fail("grid point 2: t = ${t2}, dh/dh0 = ${hh}, dh/de = ${he}; expected 1, 1, 0")
endif()
