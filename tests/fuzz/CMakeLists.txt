# The libFuzzer targets (tests/fuzz/README.md): one .cpp each, defining
# LLVMFuzzerTestOneInput. Two builds of each:
#   SHAKEDEM_BUILD_FUZZ=ON (preset fuzz, clang): <target>, linked with
#     -fsanitize=fuzzer (`make fuzz` runs them on a copy of corpus/<target>);
#   otherwise (from tests/CMakeLists.txt): <target>_replay, the target with
#     replay_main.cpp, and a ctest that replays corpus/<target> through it
#     once (label fuzz), so that `make test` checks the seeds and the targets.
if(SHAKEDEM_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 15)
  # clang 14 refuses target_clones on a function template (the chain loop's
  # AVX2 + baseline clones, src/shakedem/engine/loops/chain.cpp): in this
  # build the attribute becomes `unused`, one baseline version.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/shakedem/engine/loops/chain.cpp DIRECTORY ${CMAKE_SOURCE_DIR}
                              PROPERTIES COMPILE_OPTIONS "-Dtarget_clones(...)=unused")
endif()

set(SHAKEDEM_FUZZ_TARGETS fuzz_scenario fuzz_cli fuzz_results)
foreach(target IN LISTS SHAKEDEM_FUZZ_TARGETS)
  if(SHAKEDEM_BUILD_FUZZ)
    set(exe ${target})
    add_executable(${exe} ${target}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe ${target}_replay)
    add_executable(${exe} ${target}.cpp replay_main.cpp)
    add_test(NAME ${exe} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(${exe} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/apps)
  target_link_libraries(${exe} PRIVATE shakedem_apps shakedem_warnings)
endforeach()
