# The live page `adaptarm bridge` serves over HTTP (SPEC §12): src/ bundled with esbuild from the
# npm packages of package-lock.json (Foxglove's ws-protocol client and OMG IDL decoder, uPlot),
# into <build>/web/dist at build time, installed as share/adaptarm/web. Nothing generated is
# committed; without node/npm the bridge serves the protocol only.
# ADAPTARM_WEB_PREBUILT=DIR installs a page bundled elsewhere by bundle.sh instead (the image's
# build stage, which has no Node: docker/Dockerfile passes the host tree's build/web/dist).
set(ADAPTARM_WEB_PREBUILT "" CACHE PATH "A live page bundled by web/bundle.sh to install instead of building one")
if(ADAPTARM_WEB_PREBUILT)
  foreach(file app.js app.css index.html)
    if(NOT EXISTS ${ADAPTARM_WEB_PREBUILT}/${file})
      message(FATAL_ERROR "ADAPTARM_WEB_PREBUILT=${ADAPTARM_WEB_PREBUILT}: no ${file} (a web/bundle.sh output directory?)")
    endif()
  endforeach()
  install(DIRECTORY ${ADAPTARM_WEB_PREBUILT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptarm/web)
  return()
endif()
if(NOT ADAPTARM_NODE OR NOT ADAPTARM_NPM)
  message(WARNING "node/npm not found: the live page (web/) is not built; adaptarm bridge serves the protocol only")
  return()
endif()
set(web_build ${CMAKE_CURRENT_BINARY_DIR})
set(web_dist ${web_build}/dist)
set(web_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js ${CMAKE_CURRENT_SOURCE_DIR}/src/page.css)

# npm ci into the build tree, again when the lock file changes.
add_custom_command(
  OUTPUT ${web_build}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${web_build}
  COMMAND ${ADAPTARM_NPM} ci --no-audit --no-fund --loglevel=error
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${web_build}
  COMMENT "npm ci (web/: the live page's packages)")
add_custom_command(
  OUTPUT ${web_dist}/app.js ${web_dist}/app.css ${web_dist}/index.html
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bundle.sh ${web_build}/node_modules ${web_dist}
  DEPENDS ${web_build}/node_modules/.package-lock.json ${web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/index.html
          ${CMAKE_CURRENT_SOURCE_DIR}/bundle.sh
  COMMENT "esbuild: the live page → ${web_dist}")
add_custom_target(adaptarm_web ALL DEPENDS ${web_dist}/app.js ${web_dist}/app.css ${web_dist}/index.html)
# OPTIONAL: a tree built for the demo only (tools/demo.sh) has no page and installs without one.
install(DIRECTORY ${web_dist}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptarm/web OPTIONAL)
