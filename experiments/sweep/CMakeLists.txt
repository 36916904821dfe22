# vfe::sweep: experiment files (TOML), distributions, the Monte Carlo engine of `vfe sweep`, the
# merge of shard files and the provenance header.
vfe_module(sweep vfe::results vfe::sim tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
           nlohmann_json::nlohmann_json)
