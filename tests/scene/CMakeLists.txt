pbdvr_add_test(scene_test SOURCES scene_file_test.cc geometry_test.cc grasping_test.cc
  penetration_test.cc DEPS pbdvr_scene)
# penetration_test compares separated pairs with fcl::distance itself.
target_link_libraries(scene_test PRIVATE fcl)
