# The browser viewer of `sca view`: three.js and the page's code bundled by esbuild into one
# classic script (sca-viewer.js, an IIFE: a module script would not load from file://).
# npm ci installs the locked packages into the build tree (nothing is fetched at run or test time).
find_program(SCA_NODE_EXECUTABLE node)
find_program(SCA_NPM_EXECUTABLE npm)
if(NOT SCA_NODE_EXECUTABLE OR NOT SCA_NPM_EXECUTABLE)
  message(WARNING "node/npm not found: the viewer of `sca view` is not built (scripts/install-deps.sh installs them)")
  return()
endif()

set(SCA_VIEWER_BUILD ${PROJECT_BINARY_DIR}/viewer)
set(SCA_VIEWER_DIST ${SCA_VIEWER_BUILD}/dist PARENT_SCOPE)
set(SCA_VIEWER_NODE_MODULES ${SCA_VIEWER_BUILD}/node_modules PARENT_SCOPE)
file(MAKE_DIRECTORY ${SCA_VIEWER_BUILD}/dist)
file(GLOB SCA_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)

add_custom_command(
  OUTPUT ${SCA_VIEWER_BUILD}/npm-ci.stamp
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${SCA_VIEWER_BUILD}/
  COMMAND ${SCA_NPM_EXECUTABLE} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${SCA_VIEWER_BUILD}/npm-ci.stamp
  WORKING_DIRECTORY ${SCA_VIEWER_BUILD}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "viewer: npm ci (three.js, esbuild, playwright-core, pngjs, pixelmatch)")

add_custom_command(
  OUTPUT ${SCA_VIEWER_BUILD}/dist/sca-viewer.js ${SCA_VIEWER_BUILD}/dist/index.html
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${SCA_VIEWER_BUILD}/node_modules
          ${SCA_VIEWER_BUILD}/node_modules/.bin/esbuild
          ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --format=iife --target=es2020 --minify
          --log-level=warning --outfile=${SCA_VIEWER_BUILD}/dist/sca-viewer.js
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${SCA_VIEWER_BUILD}/dist/index.html
  DEPENDS ${SCA_VIEWER_BUILD}/npm-ci.stamp ${SCA_VIEWER_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/index.html
  COMMENT "viewer: esbuild -> sca-viewer.js")

add_custom_target(sca_viewer ALL DEPENDS ${SCA_VIEWER_BUILD}/dist/sca-viewer.js ${SCA_VIEWER_BUILD}/dist/index.html)
install(FILES ${SCA_VIEWER_BUILD}/dist/index.html ${SCA_VIEWER_BUILD}/dist/sca-viewer.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sca/viewer)
