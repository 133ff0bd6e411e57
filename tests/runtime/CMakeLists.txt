# The freestanding runtime (runtime/): against the paper's equations, the host, float, extreme
# inputs, and zero heap use (tests/support/heap_counter.h).
anfis_add_test(runtime_state_feedback_test SOURCES state_feedback_test.cc DEPS anfis_runtime)
# The Sugeno forward pass (sugeno.h, membership.h): against eqs. (11)-(15), far-out inputs, float,
# ceres::Jet derivatives, heap accounting.
anfis_add_test(runtime_sugeno_test SOURCES sugeno_test.cc
  DEPS anfis_runtime anfis_core anfis_test_heap Ceres::ceres)
# The analytic Sugeno gradient (sugeno_gradient.h): against ceres::Jet derivatives of the forward
# pass, floors and clamps, float, heap accounting.
anfis_add_test(runtime_sugeno_gradient_test SOURCES sugeno_gradient_test.cc
  DEPS anfis_runtime anfis_core anfis_test_heap Ceres::ceres)
# The fast path of the forward pass (sugeno_fast.h): against SugenoEvaluate on the committed
# observers (double and float), a grid model, extreme finite inputs and widths.
anfis_add_test(runtime_sugeno_fast_test SOURCES sugeno_fast_test.cc DEPS anfis_runtime anfis_core)
# The firmware dedicated observer (dedicated_observer.h): against the host free run on the
# committed observers, float, hand-computed recurrences, band and non-finite handling, Bind's
# checks, heap accounting.
anfis_add_test(runtime_dedicated_observer_test SOURCES dedicated_observer_test.cc
  DEPS anfis_runtime anfis_core anfis_test_heap)
# The one-step change detector (one_step_detector.h): deviations and statistic by hand, bias
# removal, a ramp's detection and change time, Gaussian false alarms, invalid and non-finite input.
anfis_add_test(runtime_one_step_detector_test SOURCES one_step_detector_test.cc DEPS anfis_runtime)
# The one-step multiple-model identification (one_step_mmo.h): paths and tests by hand, the
# disturbance test, the horizon, non-finite and huge residuals.
anfis_add_test(runtime_one_step_mmo_test SOURCES one_step_mmo_test.cc DEPS anfis_runtime)
# The FDI decision logic (fdi_logic.h): eqs. (17)-(23), the live-zero check of the u1 loop,
# persistence, hold-off, latching and NaN safety, for float and double.
anfis_add_test(runtime_fdi_logic_test SOURCES fdi_logic_test.cc DEPS anfis_runtime)
# The whole FDI (fdi_system.h) over the committed observers and models/fdi.json: Init's refusals,
# the fault-free steady state, the four faults in closed loop with the simulated rig, the live
# zero, f_U modes, the MMO rewind, re-arming, finite outputs and zero heap use.
anfis_add_test(runtime_fdi_system_test SOURCES fdi_system_test.cc
  DEPS anfis_runtime anfis_core anfis_validation anfis_test_heap)
# One-step predictors in the FDI (FdiTables::predictors) and the host side that loads them.
anfis_add_test(runtime_fdi_predictors_test SOURCES fdi_predictors_test.cc
  DEPS anfis_runtime anfis_core)

# Each header built the way firmware builds it, with explicit float and double instantiations.
anfis_add_freestanding_check(runtime_sugeno_freestanding_check freestanding/sugeno_check.cc)
anfis_add_freestanding_check(runtime_sugeno_gradient_freestanding_check
  freestanding/sugeno_gradient_check.cc)
anfis_add_freestanding_check(runtime_sugeno_fast_freestanding_check
  freestanding/sugeno_fast_check.cc)
anfis_add_freestanding_check(runtime_dedicated_observer_freestanding_check
  freestanding/dedicated_observer_check.cc)
anfis_add_freestanding_check(runtime_fdi_logic_freestanding_check freestanding/fdi_logic_check.cc)
anfis_add_freestanding_check(runtime_one_step_freestanding_check freestanding/one_step_check.cc)
anfis_add_freestanding_check(runtime_fdi_system_freestanding_check
  freestanding/fdi_system_check.cc)
