# Unit tests of module nurbs: one executable per *_test.cc.
set(_nurbs_tests
  curve_split_test.cc
  curve_test.cc
  errbound_test.cc
  fit_test.cc
  io_test.cc)
foreach(f ${_nurbs_tests})
  get_filename_component(n ${f} NAME_WE)
  pbdvr_add_test(nurbs_${n} SOURCES ${f} DEPS pbdvr_nurbs)
endforeach()
