# libFuzzer targets, one per parser of user input (fuzz/README.md). With DRLF_BUILD_FUZZERS (clang)
# they link libFuzzer and the whole build carries the sanitizers and coverage instrumentation;
# otherwise (any compiler) they link replay_main.cc. Either way ctest replays each target's seed
# corpus (fuzz/corpus/<target>/) and kept crash inputs (fuzz/regressions/<target>/).

set(DRLF_FUZZ_TARGETS
  manifest view_file camera_file print_info hci_cfg file_names grid_pattern pfm aperture_image cache)

foreach(name IN LISTS DRLF_FUZZ_TARGETS)
  set(target ${name}_fuzz)
  if(DRLF_BUILD_FUZZERS)
    add_executable(${target} ${name}_fuzz.cc)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${name}_fuzz.cc replay_main.cc)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE drlf::view drlf::integral drlf::lightfield)
  target_compile_options(${target} PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS})
  if(DRLF_BUILD_TESTS)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    if(DRLF_BUILD_FUZZERS)
      add_test(NAME fuzz_replay_${name} COMMAND ${target} -runs=0 ${inputs})
    else()
      add_test(NAME fuzz_replay_${name} COMMAND ${target} ${inputs})
    endif()
  endif()
endforeach()
