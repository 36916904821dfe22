find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)

file(GLOB vfe_experiments_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER vfe_experiments_sources EXCLUDE REGEX "(_test|_benchmark)\\.cc$")
add_library(vfe_experiments ${vfe_experiments_sources})
add_library(vfe::experiments ALIAS vfe_experiments)
target_include_directories(vfe_experiments PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_features(vfe_experiments PUBLIC cxx_std_17)
target_compile_definitions(vfe_experiments PRIVATE VFE_VERSION="${PROJECT_VERSION}"
                                                   VFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(vfe_experiments PUBLIC vfe::sim vfe::estimator ${HDF5_C_LIBRARIES}
                                             tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
                                             nlohmann_json::nlohmann_json)

file(GLOB vfe_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(vfe ${vfe_cli_sources})
target_link_libraries(vfe PRIVATE vfe::experiments CLI11::CLI11)

file(GLOB vfe_experiments_tests CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_source ${vfe_experiments_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  vfe_test(${test_name} vfe::experiments)
endforeach()

# The real-Slurm test of `vfe slurm`: starts its own single-node Slurm (munged, slurmctld, slurmd
# from Debian's slurm-wlm and munge, scripts/setup.sh) as root; every wait inside is bounded.
if(VFE_BUILD_TESTS)
  add_test(NAME slurm_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:vfe>)
  set_tests_properties(slurm_test PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
