# vfe::io: the one HDF5 layer, the IMU log formats (CSV, HDF5) and provenance.
vfe_module(io vfe::estimator ${HDF5_C_LIBRARIES})
target_include_directories(vfe_io PUBLIC ${HDF5_INCLUDE_DIRS})
