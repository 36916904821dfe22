# vfe::results: the Monte Carlo trial rows, their statistics, the HDF5 results file and its merge.
vfe_module(results vfe::io vfe::sim vfe::estimator)
