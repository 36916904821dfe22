# vfe::import: the real-log importers (KITTI, comma2k19, NovAtel) into an ImuLog.
vfe_module(import vfe::io vfe::estimator)
