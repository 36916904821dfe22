# vfe::sweep: experiment files (TOML), distributions and the Monte Carlo engine of `vfe sweep`.
vfe_module(sweep vfe::results vfe::sim tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
           nlohmann_json::nlohmann_json)
