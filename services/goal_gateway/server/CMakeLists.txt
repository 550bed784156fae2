altpilot_library(altpilot_goal_gateway_server
  SRCS serialization.cc map_service_goal_world.cc vehicle_watch.cc vehicle_history.cc goal_gateway.cc goal_grpc_service.cc rest_server.cc
       elastic_task_queue.cc openapi.cc
       goal_gateway_server.cc
  DEPS altpilot_goal_gateway altpilot_goal_proto altpilot_map_proto altpilot_pilot_proto altpilot_map_client
       altpilot_auth altpilot_rpc altpilot_config
  PRIVATE_DEPS altpilot_map_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json yaml-cpp altpilot_logging absl::strings
               absl::hash absl::flat_hash_map absl::synchronization)
# Where `npm run build` puts the dashboard (served at "/" by the REST server unless configured).
target_compile_definitions(altpilot_goal_gateway_server PRIVATE
  ALTPILOT_DEFAULT_DASHBOARD_DIR="${CMAKE_SOURCE_DIR}/clients/dashboard/dist")

altpilot_test(elastic_task_queue_test SRCS elastic_task_queue_test.cc
  DEPS altpilot_goal_gateway_server PkgConfig::HTTPLIB absl::synchronization)
altpilot_test(rest_metrics_test SRCS rest_metrics_test.cc
  DEPS altpilot_goal_gateway_server PkgConfig::HTTPLIB prometheus-cpp::core)
altpilot_test(openapi_test SRCS openapi_test.cc
  DEPS altpilot_goal_gateway_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
if(TARGET openapi_test)
  target_compile_definitions(openapi_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
altpilot_test(vehicle_history_test SRCS vehicle_history_test.cc DEPS altpilot_goal_gateway_server)
