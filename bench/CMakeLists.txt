# Benchmarks are programs, not tests: `dssdem bench` (src/cli/bench_command.cpp) times
# generated packings of any size, and bench/compare-lammps runs the same workload in LAMMPS;
# `make bench` runs both (docs/PERFORMANCE.md). Here only a smoke run, so that the verb keeps
# working: a tiny packing for a few steps, with no timing checked.
if(DSSDEM_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND dssdem bench --sizes 200 --steps 5)
  set_tests_properties(bench_smoke PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 120
    LABELS bench)
endif()
