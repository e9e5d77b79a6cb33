pbdvr_add_test(scene_test SOURCES scene_file_test.cc geometry_test.cc grasping_test.cc
  DEPS pbdvr_scene)
