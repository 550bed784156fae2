altpilot_library(altpilot_logging SRCS logging.cc)

altpilot_library(altpilot_atomic_file SRCS atomic_file.cc DEPS absl::status PRIVATE_DEPS absl::strings)

altpilot_library(altpilot_config SRCS config.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS yaml-cpp absl::strings)

altpilot_library(altpilot_geo SRCS geo/geodesy.cc
  DEPS Eigen3::Eigen absl::status absl::statusor
  PRIVATE_DEPS altpilot_geographiclib absl::strings)

altpilot_library(altpilot_rpc
  SRCS rpc/status.cc rpc/client.cc rpc/bounded_executor.cc rpc/metrics.cc rpc/server_runner.cc rpc/reflection_v1.cc rpc/reactors.cc
       rpc/tls.cc rpc/health_probe.cc
  DEPS gRPC::grpc++ gRPC::grpc++_reflection prometheus-cpp::pull prometheus-cpp::core
       absl::status absl::statusor absl::synchronization altpilot_common_proto altpilot_logging altpilot_config
  PRIVATE_DEPS absl::strings)

add_subdirectory(text)

altpilot_test(common_test SRCS geo/geodesy_test.cc geo/se2_test.cc config_test.cc rpc/bounded_executor_test.cc
  DEPS altpilot_geo altpilot_config altpilot_rpc)

altpilot_library(altpilot_auth SRCS auth/token_auth.cc
  DEPS absl::status absl::statusor absl::synchronization absl::time
  PRIVATE_DEPS yaml-cpp absl::strings OpenSSL::Crypto)
altpilot_test(auth_test SRCS auth/token_auth_test.cc DEPS altpilot_auth)

altpilot_library(altpilot_untrusted_json SRCS json/untrusted_json.cc
  DEPS nlohmann_json::nlohmann_json absl::status absl::statusor
  PRIVATE_DEPS absl::strings)
altpilot_test(untrusted_json_test SRCS json/untrusted_json_test.cc DEPS altpilot_untrusted_json)

altpilot_library(altpilot_mcap SRCS mcap/mcap.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS PkgConfig::ZSTD ZLIB::ZLIB absl::strings)
altpilot_test(mcap_test SRCS mcap/mcap_test.cc DEPS altpilot_mcap)

altpilot_library(altpilot_zstd_frame SRCS codec/zstd_frame.cc
  DEPS absl::statusor PRIVATE_DEPS PkgConfig::ZSTD absl::status absl::strings)
altpilot_library(altpilot_grid_codec SRCS grid/grid_codec.cc
  DEPS altpilot_common_proto absl::status absl::statusor
  PRIVATE_DEPS altpilot_zstd_frame absl::strings)
altpilot_test(grid_codec_test SRCS grid/grid_codec_test.cc DEPS altpilot_grid_codec PkgConfig::ZSTD)
altpilot_library(altpilot_scan_codec SRCS lidar/scan_codec.cc
  DEPS altpilot_vehicle_proto absl::status
  PRIVATE_DEPS altpilot_zstd_frame absl::strings)
altpilot_test(scan_codec_test SRCS lidar/scan_codec_test.cc DEPS altpilot_scan_codec PkgConfig::ZSTD)
