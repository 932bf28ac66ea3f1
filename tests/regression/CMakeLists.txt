# Small runs against committed reference numbers, each with its stated tolerance.
dssdem_test(regression_dss_small dss_small_test.cpp)
