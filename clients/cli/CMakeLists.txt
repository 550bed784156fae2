# The only CLI code with PCL/OpenCV headers, in a library of its own so they are compiled once.
altpilot_library(altpilot_sensor_files SRCS sensor_files.cc DEPS altpilot_sim altpilot_perception absl::status
  PRIVATE_DEPS altpilot_pcl altpilot_opencv absl::strings)

# The whole product in one process (up, drive, demo, and the service-level tests).
altpilot_library(altpilot_stack SRCS stack.cc mission_runner.cc drive_recorder.cc
  DEPS altpilot_mcap altpilot_foxglove_proto
       altpilot_map_server altpilot_sim_server altpilot_perception_server altpilot_localization_server
       altpilot_planner_server altpilot_pilot_server altpilot_goal_gateway_server altpilot_planner nlohmann_json::nlohmann_json
  PRIVATE_DEPS altpilot_pilot_proto altpilot_sim_proto altpilot_map_proto altpilot_grid_codec altpilot_scan_codec absl::strings)

altpilot_executable(altpilot
  SRCS main.cc exit.cc map_commands.cc landmark_commands.cc serve_commands.cc town_command.cc demo_command.cc
       sim_commands.cc perception_commands.cc bench_commands.cc drive_command.cc eval_command.cc
       goal_command.cc goal_bench.cc map_catalog.cc flag_parsing.cc replay_command.cc health_command.cc serving_file.cc
  DEPS altpilot_map_server altpilot_sim_server altpilot_perception_server altpilot_localization altpilot_localization_server altpilot_stack altpilot_eval altpilot_goal_gateway altpilot_sensor_files altpilot_map altpilot_town altpilot_logging
       CLI11::CLI11 nlohmann_json::nlohmann_json absl::strings absl::time PkgConfig::HTTPLIB)
# `bench goals` reads the frozen request table from the source tree by default.
set_source_files_properties(goal_bench.cc PROPERTIES COMPILE_DEFINITIONS ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
