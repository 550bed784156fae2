altpilot_library(altpilot_osm_tags SRCS osm_tag_mapping.cc internal/osm_tag_table.cc)

# Domain logic of the map service: no gRPC here.
altpilot_library(altpilot_map
  SRCS road_graph.cc road_graph_builder.cc road_index.cc road_map.cc osm_reader.cc
       landmark.cc internal/store_rules.cc sqlite_landmark_store.cc postgres_landmark_store.cc internal/pg_connection.cc
       landmark_store_factory.cc landmark_catalog.cc geojson.cc map_state.cc walk_network.cc landmark_audit.cc
  DEPS altpilot_geo altpilot_text Eigen3::Eigen absl::status absl::statusor absl::synchronization
  PRIVATE_DEPS altpilot_osm_tags altpilot_osmium altpilot_logging SQLite::SQLite3 PostgreSQL::PostgreSQL
               nlohmann_json::nlohmann_json altpilot_untrusted_json absl::strings absl::str_format)

altpilot_test(osm_tag_mapping_test SRCS osm_tag_mapping_test.cc DEPS altpilot_osm_tags)
if(TARGET osm_tag_mapping_test)
  target_compile_definitions(osm_tag_mapping_test PRIVATE ALTPILOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
# Test fixtures (OSM files written by tests), shared with the integration tests.
altpilot_library(altpilot_map_test_fixtures SRCS testing/osm_fixtures.cc
  DEPS absl::status PRIVATE_DEPS altpilot_osmium absl::strings absl::str_format)
altpilot_library(altpilot_map_test_catalog SRCS testing/search_catalog.cc DEPS altpilot_map absl::statusor)

# A throwaway PostgreSQL server (Debian's binaries) for the landmark store tests.
altpilot_library(altpilot_postgres_test_server SRCS testing/postgres_server.cc
  DEPS absl::status absl::statusor PRIVATE_DEPS altpilot_map PostgreSQL::PostgreSQL absl::strings)

altpilot_test(map_test
  SRCS road_graph_test.cc road_index_test.cc landmark_catalog_test.cc geojson_test.cc
  DEPS altpilot_map altpilot_map_test_fixtures)
# Every LandmarkStore test runs against SQLite and PostgreSQL (skipped, not passed, without the
# postgresql package).
altpilot_test(landmark_store_test SRCS landmark_store_test.cc
  DEPS altpilot_map altpilot_map_test_fixtures altpilot_postgres_test_server PostgreSQL::PostgreSQL)

file(GLOB TOWN_INTERNAL_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/internal/town_*.cc)
altpilot_library(altpilot_town SRCS town_generator.cc ${TOWN_INTERNAL_SRCS}
  DEPS absl::status absl::statusor
  PRIVATE_DEPS altpilot_geographiclib absl::strings absl::str_format)
altpilot_test(landmark_audit_test SRCS landmark_audit_test.cc DEPS altpilot_map)
altpilot_test(walk_network_test SRCS walk_network_test.cc DEPS altpilot_map altpilot_map_test_fixtures)
altpilot_test(town_generator_test SRCS town_generator_test.cc DEPS altpilot_town altpilot_osmium)

add_subdirectory(server)

# The car side of the map service: its map and landmarks mirrored for the services that need them.
altpilot_library(altpilot_map_client SRCS client/map_source.cc client/evidence_codec.cc client/evidence_spool.cc
  DEPS altpilot_map altpilot_map_proto altpilot_rpc absl::synchronization
  PRIVATE_DEPS absl::strings altpilot_logging altpilot_atomic_file nlohmann_json::nlohmann_json)
