# The learning engine (trainer/), and the Mackey-Glass accuracy bound.
anfis_add_test(trainer_least_squares_test SOURCES least_squares_test.cc DEPS anfis_trainer)
anfis_add_test(trainer_initialization_test SOURCES initialization_test.cc DEPS anfis_trainer)
anfis_add_test(trainer_hybrid_test SOURCES hybrid_trainer_test.cc DEPS anfis_trainer)
anfis_add_test(trainer_output_error_test SOURCES output_error_test.cc DEPS anfis_trainer)
anfis_add_test(trainer_structure_search_test SOURCES structure_search_test.cc DEPS anfis_trainer)
anfis_add_test(trainer_mackey_glass_test SOURCES mackey_glass_test.cc DEPS anfis_trainer)
