# The report generator's pytest suite (analysis/tests), run by ctest against this build's vfe binary.
if(VFE_BUILD_TESTS)
  add_test(NAME analysis_pytest
           COMMAND /usr/bin/python3 -m pytest ${CMAKE_CURRENT_SOURCE_DIR} -q -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(analysis_pytest PROPERTIES ENVIRONMENT "VFE_BINARY=$<TARGET_FILE:vfe>"
                                                  TIMEOUT 900)
endif()
