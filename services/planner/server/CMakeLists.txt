# The planner's gRPC adapter: proto <-> domain, per-route tracking sessions, the service and its server.
altpilot_library(altpilot_planner_server
  SRCS serialization.cc route_session.cc planner_grpc_service.cc planner_server.cc
  DEPS altpilot_planner altpilot_planner_proto altpilot_map_client altpilot_rpc altpilot_config
  PRIVATE_DEPS absl::strings altpilot_grid_codec)

altpilot_test(planner_server_serialization_test SRCS serialization_test.cc DEPS altpilot_planner_server)
altpilot_test(planner_server_test SRCS planner_server_test.cc DEPS altpilot_planner_server)
# The config test reads the shipped deploy/config/planner.yaml.
if(TARGET planner_server_test)
  target_compile_definitions(planner_server_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
