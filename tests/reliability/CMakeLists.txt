# Reliability: checkpoints and resume (SIGKILL at several points, SIGINT), faults during a run,
# results that cannot be written.
dssdem_test(reliability_resume resume_test.cpp)
dssdem_test(reliability_faults faults_test.cpp)
dssdem_test(reliability_checkpoint_format checkpoint_format_test.cpp)
