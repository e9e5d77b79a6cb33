# Objects, scene files, FCL contacts between hand and objects, virtual grasping.
pbdvr_add_library(scene SOURCES scene.cc geometry.cc penetration.cc contacts.cc grasping.cc
  DEPS pbdvr_core pbdvr_session pbdvr_hand)
# FCL stays private: no FCL type appears in a public header.
target_link_libraries(pbdvr_scene PRIVATE fcl)
