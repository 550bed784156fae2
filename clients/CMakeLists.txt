add_subdirectory(cli)
add_subdirectory(eval)

# The dashboard (clients/dashboard): npm ci from the lockfile, then esbuild bundles it into
# clients/dashboard/dist, which the goal gateway serves at "/". Skipped, saying so, without npm.
find_program(NPM npm)
if(NPM)
  file(GLOB DASHBOARD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/src/*
       ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/build.mjs)
  set(DASHBOARD_DIR ${CMAKE_CURRENT_SOURCE_DIR}/dashboard)
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/dashboard-npm-ci.stamp
    COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/dashboard-npm-ci.stamp
    DEPENDS ${DASHBOARD_DIR}/package-lock.json ${DASHBOARD_DIR}/package.json
    WORKING_DIRECTORY ${DASHBOARD_DIR}
    COMMENT "dashboard: npm ci")
  add_custom_command(
    OUTPUT ${DASHBOARD_DIR}/dist/index.html
    COMMAND ${NPM} run build --silent
    DEPENDS ${CMAKE_BINARY_DIR}/dashboard-npm-ci.stamp ${DASHBOARD_SOURCES}
    WORKING_DIRECTORY ${DASHBOARD_DIR}
    COMMENT "dashboard: bundle into clients/dashboard/dist")
  add_custom_target(dashboard ALL DEPENDS ${DASHBOARD_DIR}/dist/index.html)
else()
  message(WARNING "npm not found: the dashboard is not built (the goal gateway serves only the REST API)")
endif()
