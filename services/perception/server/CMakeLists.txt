altpilot_library(altpilot_perception_server
  SRCS serialization.cc process_request.cc perception_grpc_service.cc perception_server.cc
  DEPS altpilot_perception altpilot_perception_proto altpilot_rpc altpilot_config
  PRIVATE_DEPS altpilot_grid_codec altpilot_scan_codec absl::strings)
