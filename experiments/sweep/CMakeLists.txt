# vfe::sweep: experiment files (TOML), distributions, the Monte Carlo engine of `vfe sweep`, the
# merge of shard files and the provenance header.
vfe_module(sweep vfe::results vfe::sim tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
           nlohmann_json::nlohmann_json)

# The real-Slurm test of `vfe slurm`: starts its own single-node Slurm (munged, slurmctld, slurmd
# from Debian's slurm-wlm and munge, scripts/setup.sh) as root; every wait inside is bounded.
if(VFE_BUILD_TESTS)
  add_test(NAME slurm_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:vfe>)
  set_tests_properties(slurm_test PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
