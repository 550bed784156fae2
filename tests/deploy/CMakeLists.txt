# The deployment files, checked without a Docker engine or a cluster (check_deploy.py says what).
if(ALTPILOT_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME deploy_files COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy.py ${CMAKE_SOURCE_DIR})
    set_tests_properties(deploy_files PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  endif()
  # The image run and tested from the host (container_smoke.sh says what). Label `container`
  # only: the default run (`-L "unit|integration|e2e"`) leaves it out, the image build is long.
  #   ctest -L container --output-on-failure
  add_test(NAME container_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/container_smoke.sh ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(container_smoke PROPERTIES LABELS container SKIP_RETURN_CODE 77 TIMEOUT 3600 RUN_SERIAL TRUE)
endif()
