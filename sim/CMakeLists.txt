find_package(mujoco REQUIRED)

file(GLOB vfe_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER vfe_sim_sources EXCLUDE REGEX "(_test|_benchmark)\\.cc$")
add_library(vfe_sim ${vfe_sim_sources})
add_library(vfe::sim ALIAS vfe_sim)
target_include_directories(vfe_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(vfe_sim PUBLIC cxx_std_17)
target_compile_definitions(vfe_sim PRIVATE VFE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(vfe_sim PUBLIC vfe::estimator Eigen3::Eigen mujoco::mujoco)

file(GLOB vfe_sim_tests CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_source ${vfe_sim_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  vfe_test(${test_name} vfe::sim)
endforeach()

if(VFE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  foreach(bench sim_benchmark imu_benchmark)  # MuJoCo drive speed; IMU data from a stored drive vs simulating it
    add_executable(${bench} ${bench}.cc)
    target_link_libraries(${bench} PRIVATE vfe::sim benchmark::benchmark)
  endforeach()
endif()
