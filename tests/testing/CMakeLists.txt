# Test support linked into every GoogleTest executable (pbdvr_add_test): scratch folders and the
# small file helpers. scenes.h is header-only (it needs pbdvr_scene, which tests of the modules
# below scene do not link).
add_library(pbdvr_testing STATIC temp_dir.cc)
target_include_directories(pbdvr_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_compile_features(pbdvr_testing PUBLIC cxx_std_20)
