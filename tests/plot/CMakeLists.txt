# The PNG plots of the host simulator: tick and colour helpers, and pictures written to a
# temporary directory and read back.
dfcov_add_test(NAME test_plot SOURCES test_plot.cpp LIBS dfcov_sim_plot)
# Grids as .npy files: the bytes of a small grid against the format written out by hand.
dfcov_add_test(NAME test_npy_file SOURCES test_npy_file.cpp LIBS dfcov_sim_plot)
