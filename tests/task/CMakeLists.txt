pbdvr_add_test(task_test SOURCES recognition_test.cc program_test.cc DEPS pbdvr_task)
