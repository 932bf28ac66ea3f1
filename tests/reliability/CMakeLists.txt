# Reliability: checkpoints and resume (SIGKILL at several points, SIGINT), faults during a run,
# results that cannot be written. The checkpoint format's test restores an engine in the test
# process and steps it on (per-thread scratch rebuilt): at 1 and 2 threads; the others start the
# dssdem binary with --threads of their own.
dssdem_test(reliability_resume resume_test.cpp)
dssdem_test(reliability_faults faults_test.cpp)
dssdem_test(reliability_checkpoint_format checkpoint_format_test.cpp THREADED)
