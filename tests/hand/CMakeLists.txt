pbdvr_add_test(hand_test SOURCES hand_model_test.cc registration_test.cc DEPS pbdvr_hand)
