# The kinematic hand model driven by glove angles, and tracker-to-world registration.
pbdvr_add_library(hand SOURCES hand_model.cc postures.cc registration.cc DEPS pbdvr_core)
