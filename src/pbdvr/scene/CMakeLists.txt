# Objects, scene files, FCL contacts between hand and objects, virtual grasping.
pbdvr_add_library(scene SOURCES scene.cc geometry.cc penetration.cc contacts.cc grasping.cc
  DEPS pbdvr_core pbdvr_session pbdvr_hand)
# FCL (and libccd, octomap) load only in processes that measure contacts: libpbdvr_fcl.so.
pbdvr_add_plugin(fcl FOR scene SOURCES fcl_plugin.cc LIBS fcl Eigen3::Eigen)
