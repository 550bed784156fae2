# Domain logic of the simulator: no gRPC, no PCL/OpenCV here (image and point-cloud files are
# written by the CLI).
file(GLOB SIM_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(FILTER SIM_SRCS EXCLUDE REGEX "_test\\.cc$")
altpilot_library(altpilot_sim SRCS ${SIM_SRCS}
  DEPS altpilot_map altpilot_text altpilot_geo Eigen3::Eigen absl::status absl::statusor absl::synchronization
  PRIVATE_DEPS altpilot_atomic_file absl::strings absl::str_format)

# One test binary per *_test.cc.
file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${SIM_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  altpilot_test(sim_${test_name} SRCS ${test_src} DEPS altpilot_sim altpilot_town altpilot_map_test_fixtures)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
