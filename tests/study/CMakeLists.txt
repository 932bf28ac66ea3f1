# Tests of study/: the calibration pieces (unit), the synthetic calibration (recovers known
# parameters), the MPI path of sweep at 2 ranks and sweep --seeds.
dssdem_test(study_calibration_pieces calibration_pieces_test.cpp)
dssdem_test(study_calibrate_synthetic calibrate_synthetic_test.cpp)

# mpirun, when found, runs the MPI test; without it the test says it is skipped and why.
find_program(DSSDEM_MPIRUN NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
dssdem_test(study_mpi_sweep mpi_sweep_test.cpp)
target_compile_definitions(study_mpi_sweep PRIVATE
  DSSDEM_MPIRUN="$<IF:$<BOOL:${DSSDEM_MPIRUN}>,${DSSDEM_MPIRUN},>"
  DSSDEM_BUILT_WITH_MPI=$<BOOL:${DSSDEM_WITH_MPI}>)

# sweep --seeds: its pieces, and the sweep itself (statistics, going on after an interrupt).
dssdem_test(study_sweep_pieces sweep_pieces_test.cpp)
dssdem_test(study_sweep_seeds sweep_seeds_test.cpp)
