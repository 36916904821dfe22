cmake_minimum_required(VERSION 3.18)
project(vfe VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 compiles a C test program

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(VFE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(VFE_TOP_LEVEL ON)
endif()
option(VFE_BUILD_TESTS "Build vfe's tests" ${VFE_TOP_LEVEL})
option(VFE_BUILD_BENCHMARKS "Build vfe's benchmarks" ${VFE_TOP_LEVEL})
option(VFE_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(VFE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
if(VFE_NATIVE)
  add_compile_options(-march=native)
endif()
if(VFE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(VFE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# vfe_test(NAME LIBS...): NAME.cc beside the code, linked to LIBS and GoogleTest, registered with ctest.
function(vfe_test name)
  if(VFE_BUILD_TESTS)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "VFE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(analysis)

# The doc-test: every command in README.md and docs/*.md runs as shown, and docs/experiments.md's key
# table is `vfe sweep --list-keys` (scripts/doc_commands.py).
if(VFE_BUILD_TESTS)
  add_test(NAME doc_commands
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/doc_commands.py commands $<TARGET_FILE:vfe>)
  add_test(NAME doc_key_table
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/doc_commands.py keys $<TARGET_FILE:vfe>)
  # Release 105 s; under AddressSanitizer 869-875 s on 2 cores (2026-12-24), too close to the 900 s it
  # had: a guard against a hang, not a time limit.
  set_tests_properties(doc_commands PROPERTIES TIMEOUT 1800)
endif()
# No folder includes one above it; vfe estimate's and vfe import's libraries stay free of MuJoCo,
# OpenMP and toml++ (scripts/check_layering.py).
if(VFE_BUILD_TESTS)
  add_test(NAME layering COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_layering.py)
endif()
