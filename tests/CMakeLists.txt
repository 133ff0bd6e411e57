include(GoogleTest)
add_subdirectory(support)
add_subdirectory(runtime)
add_subdirectory(core)
add_subdirectory(plant)
add_subdirectory(trainer)
add_subdirectory(report)
add_subdirectory(validation)
add_subdirectory(cli)
add_subdirectory(interop)
# The closed-loop FDI validation spec of the default models (docs/fdi.md): every fault identified,
# no false alarm over the runs and the 24 h campaign, settling and delay bounds. Exit 1 on failure.
add_test(NAME fdi_closed_loop_validation
         COMMAND $<TARGET_FILE:anfis> validate --spec models/fdi-validation.json --quiet
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The valve FDI after a sensor alarm (models/fdi-sensor-then-valve.json): the sensor alarm, then
# the valve alarm.
add_test(NAME fdi_sensor_then_valve_validation
         COMMAND $<TARGET_FILE:anfis> validate --spec models/fdi-sensor-then-valve.json --quiet
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_subdirectory(codegen)
add_subdirectory(firmware)
# The module layering of docs/architecture.md, and a planted violation that the check must catch.
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_catches_a_violation
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layering_probe
                 -P ${PROJECT_SOURCE_DIR}/tests/layering_probe.cmake)
