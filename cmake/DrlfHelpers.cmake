# Helpers in the manner of COLMAP_ADD_LIBRARY: every layer of src/drlf is one static library that
# names the layers below it in LINK, so the link graph keeps the layering honest.

set(DRLF_WARNINGS -Wall -Wextra -Wpedantic -Wno-sign-compare -Wno-unused-parameter)
if(DRLF_WERROR)
  list(APPEND DRLF_WARNINGS -Werror)
endif()
set(DRLF_SANITIZE_FLAGS)
if(DRLF_SANITIZE)
  # Undefined behaviour is an error, not a message the suite would pass over.
  set(DRLF_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)
endif()
# Compile flags only: libFuzzer's coverage for every library object (fuzz/ links -fsanitize=fuzzer).
set(DRLF_FUZZ_COMPILE_FLAGS)
if(DRLF_BUILD_FUZZERS)
  set(DRLF_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link)
endif()

# drlf_add_library(NAME name SRCS a.cc b.cc LINK dep1 dep2)
function(drlf_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK" ${ARGN})
  add_library(drlf_${ARG_NAME} STATIC ${ARG_SRCS})
  add_library(drlf::${ARG_NAME} ALIAS drlf_${ARG_NAME})
  target_include_directories(drlf_${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(drlf_${ARG_NAME} PUBLIC ${ARG_LINK})
  target_compile_options(drlf_${ARG_NAME} PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS}
                                                  ${DRLF_FUZZ_COMPILE_FLAGS})
  target_link_options(drlf_${ARG_NAME} PUBLIC ${DRLF_SANITIZE_FLAGS})
  # Position-independent, so the same static libraries link into the Python module (python/, a
  # shared object) as well as the executables. -fno-semantic-interposition keeps GCC inlining
  # and calling the library's own functions directly, as it does without -fPIC.
  set_target_properties(drlf_${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(drlf_${ARG_NAME} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()

# drlf_add_test(NAME name SRCS a_test.cc LINK drlf::x)
function(drlf_add_test)
  if(NOT DRLF_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} drlf::testing GTest::gtest GTest::gtest_main)
  target_compile_options(${ARG_NAME} PRIVATE ${DRLF_WARNINGS} ${DRLF_SANITIZE_FLAGS})
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "DRLF_DATA_DIR=${DRLF_SHARED_DATA_DIR}")
endfunction()
