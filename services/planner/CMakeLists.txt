# Domain logic of the planner: route search, progress along the route, Frenet trajectory sampling
# and the tracking controllers (no gRPC, no simulator or perception dependency).
file(GLOB PLANNER_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(FILTER PLANNER_SRCS EXCLUDE REGEX "_test\\.cc$")
altpilot_library(altpilot_planner SRCS ${PLANNER_SRCS}
  DEPS altpilot_map altpilot_geo Eigen3::Eigen absl::status absl::statusor absl::strings)

# One test binary per *_test.cc; the simulator's vehicle model drives the closed-loop tests only.
file(GLOB PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${PLANNER_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  altpilot_test(planner_${test_name} SRCS ${test_src}
    DEPS altpilot_planner altpilot_sim altpilot_map_test_fixtures)
endforeach()
add_subdirectory(server)
