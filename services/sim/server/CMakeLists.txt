altpilot_library(altpilot_sim_server
  SRCS serialization.cc sim_grpc_service.cc sim_server.cc
  DEPS altpilot_sim altpilot_sim_proto altpilot_rpc altpilot_config
  PRIVATE_DEPS altpilot_scan_codec absl::strings)
