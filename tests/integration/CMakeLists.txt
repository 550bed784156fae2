altpilot_library(altpilot_test_probes SRCS grpc_probe.cc child_process.cc
  DEPS gRPC::grpc++ PRIVATE_DEPS PkgConfig::HTTPLIB altpilot_rpc)

altpilot_test(map_service_test SRCS map_service_test.cc
  DEPS altpilot_map_server altpilot_map_test_fixtures altpilot_test_probes LABELS integration)
altpilot_test(landmark_audit_integration_test SRCS landmark_audit_test.cc
  DEPS altpilot_map_server altpilot_map_client altpilot_map_test_fixtures altpilot_test_probes LABELS integration)
altpilot_test(map_process_test SRCS map_process_test.cc
  DEPS altpilot_map_proto altpilot_rpc altpilot_map_test_fixtures altpilot_test_probes LABELS integration)
# The process test runs the CLI binary.
if(TARGET map_process_test)
  add_dependencies(map_process_test altpilot)
endif()
altpilot_test(health_command_test SRCS health_command_test.cc
  DEPS altpilot_map_test_fixtures altpilot_test_probes LABELS integration)
if(TARGET health_command_test)
  add_dependencies(health_command_test altpilot)
  target_compile_definitions(health_command_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
altpilot_test(sim_service_test SRCS sim_service_test.cc
  DEPS altpilot_sim_server altpilot_scan_codec altpilot_town altpilot_map_test_fixtures LABELS integration)
altpilot_test(perception_service_test SRCS perception_service_test.cc
  DEPS altpilot_perception_server altpilot_grid_codec altpilot_scan_codec altpilot_sim_server altpilot_town altpilot_map_test_fixtures LABELS integration)
altpilot_test(localization_service_test SRCS localization_service_test.cc
  DEPS altpilot_localization_server altpilot_localization_testing altpilot_map_server altpilot_town
       altpilot_map_test_fixtures LABELS integration)
altpilot_test(planner_service_test SRCS planner_service_test.cc
  DEPS altpilot_planner_server altpilot_map_server altpilot_town altpilot_map_test_fixtures altpilot_sim
  LABELS integration)
altpilot_test(pilot_service_test SRCS pilot_service_test.cc
  DEPS altpilot_stack altpilot_pilot_proto altpilot_goal_proto altpilot_town altpilot_map_test_fixtures altpilot_map
  LABELS integration)
altpilot_test(eval_test SRCS eval_test.cc
  DEPS altpilot_eval altpilot_town altpilot_map_test_fixtures altpilot_test_probes absl::strings LABELS integration)
if(TARGET eval_test)
  add_dependencies(eval_test altpilot)
endif()
altpilot_test(goal_gateway_test SRCS goal_gateway_test.cc
  DEPS altpilot_stack altpilot_goal_proto altpilot_goal_llm_testing altpilot_map_test_fixtures altpilot_test_probes PkgConfig::HTTPLIB
       nlohmann_json::nlohmann_json
  LABELS integration)
if(TARGET goal_gateway_test)
  target_compile_definitions(goal_gateway_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
altpilot_test(tls_test SRCS tls_test.cc
  DEPS altpilot_map_server altpilot_goal_gateway_server altpilot_map_test_fixtures altpilot_test_probes altpilot_rpc
       PkgConfig::HTTPLIB
  LABELS integration)
if(TARGET tls_test)
  target_compile_definitions(tls_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
altpilot_test(split_deployment_test SRCS split_deployment_test.cc delay_relay.cc
  DEPS altpilot_test_probes altpilot_rpc altpilot_config altpilot_map_proto altpilot_pilot_proto PkgConfig::HTTPLIB
       nlohmann_json::nlohmann_json absl::synchronization
  LABELS integration)
if(TARGET split_deployment_test)
  target_compile_definitions(split_deployment_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                           ALTPILOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(split_deployment_test altpilot)
endif()
altpilot_test(map_source_test SRCS map_source_test.cc
  DEPS altpilot_map_client altpilot_map_server altpilot_map_test_fixtures nlohmann_json::nlohmann_json
  LABELS integration)
altpilot_test(recording_test SRCS recording_test.cc
  DEPS altpilot_stack altpilot_mcap altpilot_town altpilot_map_test_fixtures nlohmann_json::nlohmann_json
  LABELS integration)
if(TARGET recording_test)
  add_dependencies(recording_test altpilot)
  target_compile_definitions(recording_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             ALTPILOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
endif()
