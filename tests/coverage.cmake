# Coverage build only (INS_COVERAGE, preset coverage): every test needs the
# fixture coverage.zero, which deletes the gcov counters (*.gcda) first, so
# that a report counts only the run just made -- not an earlier run, and not
# the tools that ran during the build (elfcrc stamps the images).
if(INS_COVERAGE)
  add_test(NAME coverage.zero
           COMMAND find ${CMAKE_BINARY_DIR} -name "*.gcda" -type f -delete)
  set_tests_properties(coverage.zero PROPERTIES FIXTURES_SETUP gcov_zero LABELS coverage)
  get_property(_cov_tests DIRECTORY PROPERTY TESTS)
  list(REMOVE_ITEM _cov_tests coverage.zero)
  if(_cov_tests)
    set_tests_properties(${_cov_tests} PROPERTIES FIXTURES_REQUIRED gcov_zero)
  endif()
endif()
