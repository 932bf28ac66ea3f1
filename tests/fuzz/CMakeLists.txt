# Fuzzing the parsers of user files (case, scene, ball CSV, gradation CSV). With DSSDEM_FUZZ (the `fuzz` preset,
# clang): one libFuzzer executable per parser, run by tools/fuzz (`make fuzz`). In the normal
# build: the replay test of every crash a fuzz run found (regressions/) and of the seed corpora.
#
# The parsers and the checks they call, without the engine's force pass (whose SIMD shuffles
# are gcc's): what a user's file reaches before any simulation starts. The replay test links this
# library alone too, so that a source missing from the list fails `make test` (gcc) and not only
# the clang fuzz build.
set(src ${PROJECT_SOURCE_DIR}/src)
add_library(dssdem_parsers_fuzz STATIC
  ${src}/io/toml_reader.cpp ${src}/results/case_config.cpp ${src}/results/case_keys.cpp
  ${src}/results/case_table.cpp ${src}/io/scene_config.cpp
  ${src}/io/ball_csv.cpp ${src}/results/given_specimen.cpp ${src}/io/gradation_csv.cpp
  ${src}/dss/grading.cpp ${src}/dss/pluviation.cpp
  ${src}/dss/feasibility.cpp ${src}/dss/case_spec.cpp
  ${src}/dem/time_step.cpp ${src}/dem/particles.cpp ${src}/dem/material.cpp ${src}/dem/walls.cpp)
target_include_directories(dssdem_parsers_fuzz PUBLIC ${src})
target_link_libraries(dssdem_parsers_fuzz PUBLIC PkgConfig::TOMLPP fmt::fmt PRIVATE dssdem_warnings)
if(DSSDEM_FUZZ)
  foreach(target case scene balls gradation)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE dssdem_parsers_fuzz dssdem_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  add_executable(fuzz_replay replay_test.cpp)
  target_link_libraries(fuzz_replay PRIVATE dssdem_parsers_fuzz GTest::gtest_main dssdem_warnings)
  target_compile_definitions(fuzz_replay PRIVATE DSSDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(fuzz_replay PROPERTIES LABELS fuzz DISCOVERY_TIMEOUT 60)
endif()
