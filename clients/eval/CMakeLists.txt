# Evaluation harness (`altpilot eval`): scenarios, runs, metrics, and the reports written from them.

# tables.md and report.html from run records (no service code: pure formatting and plotting).
altpilot_library(altpilot_eval_report SRCS report.cc statistics.cc run_records.cc internal/report_tables.cc internal/report_paired.cc internal/report_figures.cc internal/svg_chart.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS altpilot_atomic_file nlohmann_json::nlohmann_json absl::strings absl::str_format)

altpilot_test(eval_report_test SRCS report_test.cc statistics_test.cc run_records_test.cc DEPS altpilot_eval_report)

# Scenarios, metrics, the open-loop and closed-loop runs, and their orchestration.
altpilot_library(altpilot_eval
  SRCS scenarios.cc metrics.cc tick_sample.cc route_follower.cc run_backend.cc open_loop_run.cc closed_loop_run.cc evaluation.cc fleet_audit.cc
       tick_bench.cc
  DEPS altpilot_eval_report altpilot_map altpilot_geo altpilot_sim_proto altpilot_perception_proto
       altpilot_localization_proto altpilot_planner_proto nlohmann_json::nlohmann_json Eigen3::Eigen absl::status
       absl::statusor
  PRIVATE_DEPS altpilot_map_client altpilot_atomic_file altpilot_stack altpilot_planner altpilot_sim_server altpilot_perception_server
       altpilot_localization_server altpilot_localization absl::strings absl::str_format)

altpilot_test(eval_metrics_test SRCS metrics_test.cc scenarios_test.cc fleet_audit_test.cc
  DEPS altpilot_eval altpilot_town altpilot_map_test_fixtures)
