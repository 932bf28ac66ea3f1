# Fuzzing the parsers of user files (case, scene, ball CSV). With DSSDEM_FUZZ (the `fuzz` preset,
# clang): one libFuzzer executable per parser, run by tools/fuzz (`make fuzz`). In the normal
# build: the replay test of every crash a fuzz run found (regressions/) and of the seed corpora.
if(DSSDEM_FUZZ)
  foreach(target case scene balls)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE dssdem_io dssdem_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  dssdem_test(fuzz_replay replay_test.cpp)
endif()
