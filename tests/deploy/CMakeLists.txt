# The deployment files, checked without a Docker engine or a cluster (check_deploy.py says what).
if(ALTPILOT_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME deploy_files COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy.py ${CMAKE_SOURCE_DIR})
    set_tests_properties(deploy_files PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  endif()
endif()
