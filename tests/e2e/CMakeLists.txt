# End to end in a real browser (needs Debian's chromium and the built dashboard; skipped, saying
# so, without chromium or node).
altpilot_test(dashboard_e2e_test SRCS dashboard_e2e_test.cc
  DEPS altpilot_stack altpilot_test_probes altpilot_map_test_fixtures altpilot_town altpilot_map_proto altpilot_rpc
       PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  LABELS e2e)
if(TARGET dashboard_e2e_test)
  target_compile_definitions(dashboard_e2e_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             ALTPILOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(dashboard_e2e_test altpilot)
  if(TARGET dashboard)
    add_dependencies(dashboard_e2e_test dashboard)
  endif()
endif()
# The dashboard's own unit tests (node's test runner; package.json "test").
find_program(ALTPILOT_NPM npm)
if(ALTPILOT_NPM AND EXISTS "${CMAKE_SOURCE_DIR}/clients/dashboard/node_modules")
  add_test(NAME dashboard_unit_test COMMAND ${ALTPILOT_NPM} test --silent
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}/clients/dashboard")
  set_tests_properties(dashboard_unit_test PROPERTIES LABELS unit)
endif()
