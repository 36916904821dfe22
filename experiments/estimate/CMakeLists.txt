# vfe::estimate: the single-log tool behind `vfe estimate` (run the estimator, format the output).
vfe_module(estimate vfe::io vfe::estimator nlohmann_json::nlohmann_json)
if(VFE_BUILD_TESTS)
  target_link_libraries(estimate_run_test PRIVATE vfe::import)
endif()
