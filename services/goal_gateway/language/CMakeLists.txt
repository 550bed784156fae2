# The goal gateway's offline parser: a rider's sentence -> a short place description, by an
# intent lexicon over WordNet lemmas (no network).
altpilot_library(altpilot_goal_language
  SRCS offline_goal_parser.cc internal/cue.cc internal/intent_table.cc internal/request.cc internal/spelling.cc
  DEPS altpilot_text absl::status absl::statusor
  PRIVATE_DEPS altpilot_osm_tags absl::strings)

altpilot_test(goal_language_test SRCS offline_goal_parser_test.cc DEPS altpilot_goal_language)
# The accuracy tables: parser -> LandmarkCatalog::Search over landmarks of an OSM fixture.
altpilot_test(goal_language_accuracy_test SRCS goal_language_accuracy_test.cc testing/accuracy_tables.cc
  DEPS altpilot_goal_language altpilot_map altpilot_map_test_fixtures altpilot_map_test_catalog)
