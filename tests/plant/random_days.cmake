# The random fault-free days and the validator's random_days campaign (plant/fault_free_day.h,
# fdi_validation.h) over the committed observers.
anfis_add_test(plant_fault_free_day_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fault_free_day_test.cc
  DEPS anfis_plant_validation)
