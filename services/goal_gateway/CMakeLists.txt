# The goal gateway: language requests (offline parser or an LLM) → a landmark or a point → a pilot
# mission; gRPC and REST/JSON for apps and the dashboard.
add_subdirectory(language)  # the offline parser
add_subdirectory(llm)       # the OpenAI-compatible LLM backend

# Domain logic: no gRPC, no HTTP.
altpilot_library(altpilot_goal_gateway
  SRCS goal_text_parser.cc goal_resolver.cc goal_store.cc request_table.cc
  DEPS altpilot_goal_language altpilot_goal_llm altpilot_map altpilot_planner altpilot_geo Eigen3::Eigen
       absl::status absl::statusor absl::synchronization
  PRIVATE_DEPS altpilot_logging SQLite::SQLite3 absl::strings absl::str_format)

altpilot_test(goal_resolver_test SRCS goal_resolver_test.cc goal_store_test.cc request_table_test.cc
  DEPS altpilot_goal_gateway altpilot_map altpilot_map_test_fixtures altpilot_map_test_catalog)
# The frozen table of riders' requests through the whole resolver (testdata/frozen_requests.tsv).
altpilot_test(frozen_table_accuracy_test SRCS frozen_table_accuracy_test.cc
  DEPS altpilot_goal_gateway altpilot_map altpilot_map_test_fixtures altpilot_map_test_catalog)
if(TARGET frozen_table_accuracy_test)
  target_compile_definitions(frozen_table_accuracy_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
# The LLM-or-offline chain against a scripted OpenAI-compatible server on loopback.
altpilot_test(goal_text_parser_test SRCS goal_text_parser_test.cc DEPS altpilot_goal_gateway altpilot_goal_llm_testing)

add_subdirectory(server)
