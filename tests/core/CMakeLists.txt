pbdvr_add_test(core_test SOURCES csv_test.cc options_test.cc atomic_file_test.cc random_test.cc
               parallel_test.cc regular_file_test.cc
               DEPS pbdvr_core)
