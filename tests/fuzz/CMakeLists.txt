# Fuzz targets: each *_fuzzer.cc is LLVMFuzzerTestOneInput over one parser of outside input.
# In every build each is linked with corpus_main.cc and run by ctest on its committed corpus
# (corpus/NAME/): the inputs that found bugs stay regression tests. With -DALTPILOT_FUZZ=ON
# (clang; the whole build instrumented for libFuzzer, ASan and UBSan) each is also a libFuzzer
# binary NAME_fuzzer, and ctest runs it for a short fixed budget (label fuzz; scripts/fuzz.sh runs
# them longer).
if(NOT ALTPILOT_BUILD_TESTS)
  return()
endif()
set(FUZZ_DEPS_geojson altpilot_map)
set(FUZZ_DEPS_osm altpilot_map)
set(FUZZ_DEPS_tag altpilot_map altpilot_utf8 nlohmann_json::nlohmann_json)
set(FUZZ_DEPS_llm_reply altpilot_goal_llm altpilot_utf8)
set(FUZZ_DEPS_rest_body altpilot_goal_proto altpilot_map_proto altpilot_untrusted_json)
set(FUZZ_DEPS_config altpilot_config)
set(FUZZ_DEPS_tokens altpilot_auth)
set(FUZZ_DEPS_mcap altpilot_mcap)
set(ALTPILOT_FUZZ_SECONDS 15 CACHE STRING "Seconds each libFuzzer target runs in the suite (ALTPILOT_FUZZ builds)")

foreach(name geojson osm tag llm_reply rest_body config tokens mcap)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_executable(${name}_corpus_test ${name}_fuzzer.cc corpus_main.cc)
  set_target_properties(${name}_corpus_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_options(${name}_corpus_test PRIVATE ${ALTPILOT_WARNINGS})
  target_include_directories(${name}_corpus_test PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name}_corpus_test PRIVATE ${FUZZ_DEPS_${name}})
  add_test(NAME fuzz_corpus.${name} COMMAND ${name}_corpus_test ${corpus})
  set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS unit)
  if(ALTPILOT_FUZZ)
    add_executable(${name}_fuzzer ${name}_fuzzer.cc)
    set_target_properties(${name}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    target_compile_options(${name}_fuzzer PRIVATE ${ALTPILOT_WARNINGS})
    target_include_directories(${name}_fuzzer PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name}_fuzzer PRIVATE ${FUZZ_DEPS_${name}})
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    # New inputs go to a scratch copy; the committed corpus is only read.
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                     ${CMAKE_COMMAND} -E chdir ${CMAKE_BINARY_DIR}/fuzz
                     $<TARGET_FILE:${name}_fuzzer> -max_total_time=${ALTPILOT_FUZZ_SECONDS} -rss_limit_mb=2048
                     -timeout=10 -max_len=65536 ${CMAKE_BINARY_DIR}/fuzz/${name}-work ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
    file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/${name}-work)
  endif()
endforeach()
