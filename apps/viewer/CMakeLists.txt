# Browser viewer bundle (issue 13): index.html and viewer.js (one IIFE with three.js and the CSS
# inside, nothing loaded from the network) in ${CMAKE_BINARY_DIR}/share/pbdvr/viewer, which is
# bin/../share/pbdvr/viewer for the pbdvr binary in the build tree and in an install alike.
# Needs Node.js and npm: the packages are pinned in package-lock.json and installed by `npm ci`.
find_program(PBDVR_NODE_EXECUTABLE node)
find_program(PBDVR_NPM_EXECUTABLE npm)
set(_pbdvr_viewer_default OFF)
if(PBDVR_NODE_EXECUTABLE AND PBDVR_NPM_EXECUTABLE)
  set(_pbdvr_viewer_default ON)
endif()
option(PBDVR_VIEWER "Build the browser viewer bundle (apps/viewer; needs node and npm)"
       ${_pbdvr_viewer_default})
if(NOT PBDVR_VIEWER)
  if(NOT _pbdvr_viewer_default)
    message(STATUS "pbdvr viewer: OFF, node or npm not found (scripts/install-deps.sh installs "
                   "Debian's nodejs and npm); `pbdvr view` will have no page to serve")
  else()
    message(STATUS "pbdvr viewer: OFF (PBDVR_VIEWER=OFF)")
  endif()
  return()
endif()
if(NOT PBDVR_NODE_EXECUTABLE OR NOT PBDVR_NPM_EXECUTABLE)
  message(FATAL_ERROR "PBDVR_VIEWER=ON needs node and npm on PATH (scripts/install-deps.sh)")
endif()
message(STATUS "pbdvr viewer: ON (${PBDVR_NODE_EXECUTABLE})")

set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(PBDVR_VIEWER_DIR ${CMAKE_BINARY_DIR}/share/pbdvr/viewer
    CACHE INTERNAL "Where the viewer bundle is built")
# npm ci runs again when node_modules is missing (the stamp goes with it) or the lock file is
# newer than the last install.
set(_stamp ${_dir}/node_modules/.pbdvr-npm-ci.stamp)
add_custom_command(
  OUTPUT ${_stamp}
  COMMAND ${PBDVR_NPM_EXECUTABLE} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
  DEPENDS ${_dir}/package.json ${_dir}/package-lock.json
  WORKING_DIRECTORY ${_dir}
  COMMENT "viewer: npm ci (apps/viewer/package-lock.json)"
  VERBATIM)
file(GLOB _pbdvr_viewer_sources CONFIGURE_DEPENDS ${_dir}/src/*.js ${_dir}/src/*.css)
add_custom_command(
  OUTPUT ${PBDVR_VIEWER_DIR}/viewer.js
  COMMAND ${_dir}/node_modules/.bin/esbuild src/main.js --bundle
          --format=iife --minify --legal-comments=none --loader:.css=text --target=es2022
          --log-level=warning --outfile=${PBDVR_VIEWER_DIR}/viewer.js
  DEPENDS ${_stamp} ${_pbdvr_viewer_sources}
  WORKING_DIRECTORY ${_dir}
  COMMENT "viewer: esbuild -> share/pbdvr/viewer/viewer.js"
  VERBATIM)
add_custom_command(
  OUTPUT ${PBDVR_VIEWER_DIR}/index.html
  COMMAND ${CMAKE_COMMAND} -E copy ${_dir}/index.html ${PBDVR_VIEWER_DIR}/index.html
  DEPENDS ${_dir}/index.html
  VERBATIM)
add_custom_target(pbdvr_viewer_web ALL
                  DEPENDS ${PBDVR_VIEWER_DIR}/viewer.js ${PBDVR_VIEWER_DIR}/index.html)
# The binary serves and exports the bundle, so building pbdvr builds it first.
if(TARGET pbdvr)
  add_dependencies(pbdvr pbdvr_viewer_web)
endif()
install(FILES ${PBDVR_VIEWER_DIR}/index.html ${PBDVR_VIEWER_DIR}/viewer.js
        DESTINATION share/pbdvr/viewer)
