# Domain logic of localization: the particle filter and its observation models (no gRPC).
file(GLOB LOCALIZATION_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(FILTER LOCALIZATION_SRCS EXCLUDE REGEX "_test\\.cc$")
altpilot_library(altpilot_localization SRCS ${LOCALIZATION_SRCS}
  DEPS altpilot_map altpilot_perception altpilot_geo Eigen3::Eigen absl::status absl::statusor absl::synchronization
  PRIVATE_DEPS altpilot_town absl::strings absl::str_format)

add_subdirectory(server)

# The vehicle side of a localization run in-process (simulator + perception's request path), for
# tests of the filter on simulated frames.
altpilot_library(altpilot_localization_testing SRCS testing/sim_drive.cc
  DEPS altpilot_localization altpilot_sim altpilot_perception_proto altpilot_text
  PRIVATE_DEPS altpilot_sim_server altpilot_perception_server absl::strings)

file(GLOB LOCALIZATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${LOCALIZATION_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  altpilot_test(localization_${test_name} SRCS ${test_src}
    DEPS altpilot_localization altpilot_localization_testing altpilot_localization_server altpilot_sim altpilot_town
         altpilot_map_test_fixtures)
endforeach()
