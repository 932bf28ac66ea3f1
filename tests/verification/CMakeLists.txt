# Physics against analytic solutions (docs/PHYSICS.md), one file per topic. The tests of one ball
# to a few hundred over 1e5 steps pin themselves to one thread: a parallel region per step costs
# more than the work, badly so on a loaded machine, and the results do not depend on the thread
# count, which thread_determinism checks (1 against 2 threads). history_rebuild, near_pairs and
# state_records check what the threads share (the neighbour list, the pairs each thread sorts out,
# the state records each thread carries) and run at both.
dssdem_test(verification_impact_restitution impact_restitution_test.cpp)
dssdem_test(verification_energy_conservation energy_conservation_test.cpp)
dssdem_test(verification_sliding_to_rolling sliding_to_rolling_test.cpp)
dssdem_test(verification_static_column static_column_test.cpp)
dssdem_test(verification_local_damping local_damping_test.cpp)
dssdem_test(verification_history_rebuild history_rebuild_test.cpp THREADED)
dssdem_test(verification_critical_time_step critical_time_step_test.cpp)
dssdem_test(verification_time_step_refusal time_step_refusal_test.cpp)
dssdem_test(verification_thread_determinism thread_determinism_test.cpp)
dssdem_test(verification_state_records state_records_test.cpp THREADED)
dssdem_test(verification_near_pairs near_pairs_test.cpp THREADED)
dssdem_test(verification_footprint footprint_test.cpp THREADED)
dssdem_test(verification_law_details law_details_test.cpp)
dssdem_test(verification_hertz_mindlin hertz_mindlin_test.cpp)
dssdem_test(verification_rolling_resistance rolling_resistance_test.cpp)
