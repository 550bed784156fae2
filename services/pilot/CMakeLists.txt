# The pilot: the mission state machine, the perception-only creep controller and the obstacle
# memory (no gRPC), and in server/ the executive that runs the tick loop against the services.
altpilot_library(altpilot_pilot SRCS mission_machine.cc creep_controller.cc obstacle_memory.cc
  DEPS altpilot_localization altpilot_planner altpilot_perception Eigen3::Eigen absl::status PRIVATE_DEPS absl::strings)

file(GLOB PILOT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${PILOT_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  altpilot_test(pilot_${test_name} SRCS ${test_src} DEPS altpilot_pilot)
endforeach()

add_subdirectory(server)
