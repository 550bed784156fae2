altpilot_library(altpilot_map_server
  SRCS serialization.cc map_grpc_service.cc map_server.cc
  DEPS altpilot_map altpilot_map_proto altpilot_rpc altpilot_config
  PRIVATE_DEPS altpilot_map_client altpilot_logging absl::strings OpenSSL::Crypto)
