pbdvr_add_test(task_test SOURCES recognition_test.cc program_test.cc DEPS pbdvr_task)
# The thesis experiments end to end (synthetic sessions -> grasping -> recognition).
pbdvr_add_test(task_ch3_test SOURCES ch3_experiments_test.cc DEPS pbdvr_synth pbdvr_task)
