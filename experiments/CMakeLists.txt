# experiments/: one folder per concern, each one library (vfe::NAME) with its tests beside the code.
# Layering (a folder includes only the folders before it, and estimator/ and sim/):
#   io (HDF5 layer, IMU log formats, atomic output files, build info)  <- estimate (single-log tool);
#   io  <- import (real-log importers)
#   io  <- results (trial rows, statistics, results file)  <- sweep (experiment config, Monte Carlo, merge)
#   cli (the `vfe` executable: commands only) uses them all.
# vfe::io, vfe::import and vfe::estimate do not link MuJoCo, OpenMP or toml++ (layering_check below).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)

# vfe_module(NAME DEPS...): the library vfe::NAME of the calling folder's .cc files (tests and
# benchmarks aside), linked to DEPS, and one ctest per NAME/*_test.cc linked to vfe::NAME.
function(vfe_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  list(FILTER sources EXCLUDE REGEX "(_test|_benchmark)\\.cc$")
  add_library(vfe_${name} ${sources})
  add_library(vfe::${name} ALIAS vfe_${name})
  target_include_directories(vfe_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_features(vfe_${name} PUBLIC cxx_std_17)
  target_compile_definitions(vfe_${name} PRIVATE VFE_VERSION="${PROJECT_VERSION}"
                                                 VFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(vfe_${name} PUBLIC ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  foreach(test_source ${tests})
    get_filename_component(test_name ${test_source} NAME_WE)
    vfe_test(${test_name} vfe::${name})
  endforeach()
endfunction()

add_subdirectory(io)
add_subdirectory(import)
add_subdirectory(estimate)
add_subdirectory(results)
add_subdirectory(sweep)
add_subdirectory(design)
add_subdirectory(cli)
