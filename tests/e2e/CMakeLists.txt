# End to end in a real browser (needs Debian's chromium and the built dashboard; skipped, saying
# so, without chromium or node).
altpilot_test(dashboard_e2e_test SRCS dashboard_e2e_test.cc
  DEPS altpilot_stack altpilot_test_probes altpilot_map_test_fixtures altpilot_town PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  LABELS e2e)
if(TARGET dashboard_e2e_test)
  target_compile_definitions(dashboard_e2e_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             ALTPILOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(dashboard_e2e_test altpilot)
  if(TARGET dashboard)
    add_dependencies(dashboard_e2e_test dashboard)
  endif()
endif()
