# Fuzz targets (docs/fuzzing.md): one *_fuzzer.cpp per input kind, each written with
# GRASPCHECK_FUZZ_TARGET (fuzz_util.h).
#  - Every build: `fuzz_replay`, all targets in one binary, runs the committed seeds
#    (seeds/TARGET) and the crashing inputs kept as regressions (regressions/TARGET) as the CTest
#    tests fuzz_regressions_TARGET.
#  - GRASPCHECK_FUZZ (clang): one libFuzzer binary per target, build-dir/fuzz/TARGET_fuzzer;
#    .ci/fuzz.sh TARGET SECONDS runs one.
set(GRASPCHECK_FUZZ_TARGETS mesh urdf profile scene suite grasps trials results contacts)
# The contacts target runs the quality command in-process (its parser, then planner's
# QualityInputFromJson), so it compiles the command with its CLI11 parsing.
set(contacts_cli_sources ${GRASPCHECK_SOURCE_DIR}/validation/cli/command.cpp ${GRASPCHECK_SOURCE_DIR}/validation/cli/parse.cpp
                         ${GRASPCHECK_SOURCE_DIR}/validation/cli/cmd_quality.cpp)
set(fuzz_sources)
foreach(t ${GRASPCHECK_FUZZ_TARGETS})
  list(APPEND fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/${t}_fuzzer.cpp)
endforeach()

add_executable(fuzz_replay replay_main.cpp fuzz_util.cpp ${fuzz_sources} ${contacts_cli_sources})
target_compile_definitions(fuzz_replay PRIVATE GRASPCHECK_FUZZ_REPLAY)
target_link_libraries(fuzz_replay PRIVATE validation CLI11::CLI11)
# Bundled files that are valid inputs of a target as they are (no selector byte).
file(GLOB replay_profile ${GRASPCHECK_SOURCE_DIR}/assets/grippers/*.profile.json)
file(GLOB replay_scene ${GRASPCHECK_SOURCE_DIR}/assets/scenes/*.json)
file(GLOB replay_suite ${GRASPCHECK_SOURCE_DIR}/assets/suites/*.json)
file(GLOB replay_trials ${GRASPCHECK_SOURCE_DIR}/results/baseline/trials.jsonl)
foreach(t ${GRASPCHECK_FUZZ_TARGETS})
  set(inputs ${replay_${t}})
  foreach(kind seeds regressions)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${t})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${t})
    endif()
  endforeach()
  if(inputs)
    add_test(NAME fuzz_regressions_${t} COMMAND fuzz_replay ${t} ${inputs})
    set_tests_properties(fuzz_regressions_${t} PROPERTIES TIMEOUT 300)
  endif()
endforeach()

if(GRASPCHECK_FUZZ)
  # The planner's readers need only the planner library; the others need validation (and so
  # sim and render), which a `--target mesh_fuzzer` build then does not compile.
  set(planner_targets mesh urdf profile scene grasps contacts)
  add_library(fuzz_util STATIC fuzz_util.cpp)
  target_link_libraries(fuzz_util PUBLIC planner)
  foreach(t ${GRASPCHECK_FUZZ_TARGETS})
    add_executable(${t}_fuzzer ${t}_fuzzer.cpp)
    target_link_libraries(${t}_fuzzer PRIVATE fuzz_util)
    if(NOT t IN_LIST planner_targets)
      target_link_libraries(${t}_fuzzer PRIVATE validation)
    endif()
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
    set_target_properties(${t}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
  target_sources(contacts_fuzzer PRIVATE ${contacts_cli_sources})
  target_link_libraries(contacts_fuzzer PRIVATE CLI11::CLI11)
  add_custom_target(fuzzers)
  foreach(t ${GRASPCHECK_FUZZ_TARGETS})
    add_dependencies(fuzzers ${t}_fuzzer)
  endforeach()
endif()
