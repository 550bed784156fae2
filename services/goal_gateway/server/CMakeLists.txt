altpilot_library(altpilot_goal_gateway_server
  SRCS serialization.cc map_service_goal_world.cc vehicle_watch.cc vehicle_history.cc goal_gateway.cc goal_grpc_service.cc rest_server.cc
       elastic_task_queue.cc openapi.cc
       goal_gateway_server.cc
  DEPS altpilot_goal_gateway altpilot_goal_proto altpilot_map_proto altpilot_pilot_proto altpilot_map_client
       altpilot_auth altpilot_rpc altpilot_config
  PRIVATE_DEPS altpilot_map_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json yaml-cpp altpilot_logging absl::strings
               absl::hash absl::flat_hash_map absl::synchronization)
# The dashboard the REST server serves at "/" unless rest.dashboard_dir says otherwise: where
# `npm run build` puts it, or where an installation keeps it (the image: /opt/altpilot/dashboard).
set(ALTPILOT_DASHBOARD_DIR "${CMAKE_SOURCE_DIR}/clients/dashboard/dist" CACHE PATH
    "Default goal_gateway.rest.dashboard_dir: the built dashboard")
target_compile_definitions(altpilot_goal_gateway_server PRIVATE
  ALTPILOT_DEFAULT_DASHBOARD_DIR="${ALTPILOT_DASHBOARD_DIR}")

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
