# vfe::io: the one HDF5 layer (hdf5.h) and the IMU log formats (CSV, HDF5).
vfe_module(io vfe::estimator nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_include_directories(vfe_io PUBLIC ${HDF5_INCLUDE_DIRS})
