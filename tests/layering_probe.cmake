# Copies the module folders to WORK, plants a plant/ -> validation/ include, and requires
# scripts/check-layering.sh to fail on it naming the file (run by ctest: layering_catches_a_violation).
file(REMOVE_RECURSE ${WORK})
foreach(m runtime core plant trainer codegen report validation cli)
  file(COPY ${SOURCE}/${m} DESTINATION ${WORK})
endforeach()
file(APPEND ${WORK}/plant/src/simulator.cc "#include \"anfis/validation/fdi_loop.h\"\n")
execute_process(COMMAND ${SOURCE}/scripts/check-layering.sh ${WORK}
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
file(REMOVE_RECURSE ${WORK})
if(rc EQUAL 0 OR NOT err MATCHES "plant/src/simulator.cc:[0-9]+: plant/ may not include anfis/validation/")
  message(FATAL_ERROR "check-layering.sh missed the planted violation (exit ${rc}): ${err}")
endif()
message(STATUS "check-layering.sh caught the planted violation")
