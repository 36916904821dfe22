# vfe::import: the real-log importers (KITTI, comma2k19, NovAtel) into an ImuLog.
vfe_module(import vfe::estimator)
if(VFE_BUILD_TESTS)
  target_link_libraries(log_import_test PRIVATE vfe::io)
endif()
