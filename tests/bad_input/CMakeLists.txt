# The bad-input corpus (one file per class of error, each with its expected message), run through
# the dssdem binary.
dssdem_test(bad_input_corpus bad_input_test.cpp)
