altpilot_library(altpilot_pilot_server SRCS pilot.cc pilot_server.cc status_view.cc
  DEPS altpilot_pilot altpilot_pilot_proto altpilot_localization_proto altpilot_planner_proto altpilot_sim_proto
       altpilot_perception_proto altpilot_perception_server altpilot_localization_server altpilot_map_client altpilot_rpc altpilot_config
  PRIVATE_DEPS absl::strings altpilot_logging)
altpilot_test(status_view_test SRCS status_view_test.cc DEPS altpilot_pilot_server)
# The config test reads the shipped deploy/config/pilot.yaml.
altpilot_test(pilot_server_config_test SRCS pilot_server_config_test.cc DEPS altpilot_pilot_server)
if(TARGET pilot_server_config_test)
  target_compile_definitions(pilot_server_config_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
