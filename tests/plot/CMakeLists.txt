# The PNG plots of the host simulator: tick and colour helpers, and pictures written to a
# temporary directory and read back.
dfcov_add_test(NAME test_plot SOURCES test_plot.cpp LIBS dfcov_sim_plot)
