# Unit tests of module nurbs: one executable per *_test.cc.
file(GLOB _nurbs_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(f ${_nurbs_tests})
  get_filename_component(n ${f} NAME_WE)
  pbdvr_add_test(nurbs_${n} SOURCES ${f} DEPS pbdvr_nurbs)
endforeach()
