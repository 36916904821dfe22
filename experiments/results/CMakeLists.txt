# vfe::results: the Monte Carlo trial rows, their statistics and the HDF5 results file.
vfe_module(results vfe::io vfe::sim vfe::estimator)
