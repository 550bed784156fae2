# Domain logic of perception: no gRPC, and no simulator (the camera's features arrive as a feature
# image; see feature_image_encoder.h). PCL and OpenCV are private: only the .cc files that need
# them include them (road segmentation, BEV/ESDF).
file(GLOB PERCEPTION_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(FILTER PERCEPTION_SRCS EXCLUDE REGEX "_test\\.cc$")
list(FILTER PERCEPTION_SRCS EXCLUDE REGEX "internal/road_evaluation\\.cc$")
altpilot_library(altpilot_perception SRCS ${PERCEPTION_SRCS}
  DEPS altpilot_geo altpilot_text Eigen3::Eigen absl::status absl::statusor absl::synchronization
  PRIVATE_DEPS altpilot_pcl altpilot_opencv absl::strings absl::str_format)

# Scoring perception against the simulator's truth (tests and benchmarks only).
altpilot_library(altpilot_perception_sim_testing SRCS ${CMAKE_CURRENT_SOURCE_DIR}/internal/road_evaluation.cc
  DEPS altpilot_perception altpilot_sim altpilot_map)

file(GLOB PERCEPTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${PERCEPTION_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  altpilot_test(perception_${test_name} SRCS ${test_src}
    DEPS altpilot_perception altpilot_perception_sim_testing altpilot_sim altpilot_town altpilot_map_test_fixtures)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
