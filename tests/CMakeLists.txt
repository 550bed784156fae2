add_subdirectory(integration)
add_subdirectory(bench)
add_subdirectory(e2e)
add_subdirectory(deploy)
