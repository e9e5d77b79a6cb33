# The Python module `pbdvr` (python/README.md): a pybind11 extension `pbdvr._pbdvr` over the
# module libraries plus the pure-Python package files, laid out in build/python/pbdvr so that
# `PYTHONPATH=build/python python3 -c "import pbdvr"` works from the build tree.
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (it would re-optimise every library at each link, minutes
# on the 2-core CI machine) and no strip. Split by area so that a change rebuilds one file.
pybind11_add_module(pbdvr_python MODULE NO_EXTRAS
  src/module.cc src/common.cc src/bind_session.cc src/bind_signal.cc src/bind_traj.cc
  src/bind_hmm.cc src/bind_nurbs.cc src/bind_robot.cc src/bind_grasp_stats.cc)
set_target_properties(pbdvr_python PROPERTIES
  OUTPUT_NAME _pbdvr
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/pbdvr)
target_include_directories(pbdvr_python PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(pbdvr_python PRIVATE pbdvr_session pbdvr_signal pbdvr_hmm pbdvr_nurbs
                                           pbdvr_traj pbdvr_robot pbdvr_grasp pbdvr_stats
                                           pbdvr_guidance)
# The static libraries' symbols stay inside the module (hidden), so two extension modules
# built from pbdvr never clash and the linker may bind them locally.
target_link_options(pbdvr_python PRIVATE -Wl,--exclude-libs,ALL)

# A shared object can only contain position-independent code: the libraries the module links
# (and theirs) are built with -fPIC when the module is built (same compile time, and the CLI
# and tests link the same objects; Debian's default -fPIE objects cannot go into a .so, their
# thread_local and extern data accesses use executable-only relocations).
foreach(m core session hand signal hmm nurbs traj scene task robot grasp stats guidance)
  if(TARGET pbdvr_${m})
    set_target_properties(pbdvr_${m} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

set(_py_files __init__.py _pbdvr.pyi py.typed)
foreach(f ${_py_files})
  configure_file(pbdvr/${f} ${PROJECT_BINARY_DIR}/python/pbdvr/${f} COPYONLY)
endforeach()

# `cmake --install build` puts the package where Debian's python3 finds it for the prefix
# (/usr/local/lib/python3.11/dist-packages by default).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(PBDVR_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Install folder of the pbdvr Python package, relative to the prefix")
install(TARGETS pbdvr_python LIBRARY DESTINATION ${PBDVR_PYTHON_INSTALL_DIR}/pbdvr)
# The plugins the module loads on first use (pbdvr/core/plugin.h looks beside the module).
get_property(_plugins GLOBAL PROPERTY PBDVR_PLUGIN_TARGETS)
install(TARGETS ${_plugins} LIBRARY DESTINATION ${PBDVR_PYTHON_INSTALL_DIR}/pbdvr)
list(TRANSFORM _py_files PREPEND pbdvr/)
install(FILES ${_py_files} DESTINATION ${PBDVR_PYTHON_INSTALL_DIR}/pbdvr)
