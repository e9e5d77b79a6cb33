# The viewer (issue 13, thesis ch. 2 virtual environment): the scene document written from the
# pipeline's modules, and the local HTTP server of `pbdvr view` (Boost.Beast, header-only,
# kept out of the public headers).
pbdvr_add_library(viewer
  SOURCES scene_document.cc document_builder.cc scene_session.cc scene_curve.cc scene_learn.cc
          scene_robot.cc server.cc live.cc
  DEPS pbdvr_core pbdvr_session pbdvr_nurbs pbdvr_traj pbdvr_hand pbdvr_scene pbdvr_task
       pbdvr_robot pbdvr_capture pbdvr_guidance Threads::Threads)
target_link_libraries(pbdvr_viewer PRIVATE pbdvr::fmt Boost::headers)
