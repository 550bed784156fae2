altpilot_library(altpilot_localization_server
  SRCS serialization.cc session.cc localization_grpc_service.cc localization_server.cc
  DEPS altpilot_localization altpilot_localization_proto altpilot_map_client altpilot_rpc altpilot_config
  PRIVATE_DEPS absl::strings altpilot_logging)
