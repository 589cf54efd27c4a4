# Coverage build only (INS_COVERAGE, preset coverage): every test needs the
# fixture coverage.zero, which deletes the gcov counters (*.gcda) first, so
# that a report counts only the run just made -- not an earlier run, and not
# the tools that ran during the build (elfcrc stamps the images) -- and
# stamps the run (coverage.stamp), so that tools/coverage-report.sh can
# refuse counters older than the build.
if(INS_COVERAGE)
  add_test(NAME coverage.zero
           COMMAND sh -c "find \"$1\" -name '*.gcda' -type f -delete && touch \"$1/coverage.stamp\""
                   sh ${CMAKE_BINARY_DIR})
  set_tests_properties(coverage.zero PROPERTIES FIXTURES_SETUP gcov_zero LABELS coverage)
  get_property(_cov_tests DIRECTORY PROPERTY TESTS)
  list(REMOVE_ITEM _cov_tests coverage.zero)
  if(_cov_tests)
    set_tests_properties(${_cov_tests} PROPERTIES FIXTURES_REQUIRED gcov_zero)
  endif()
endif()
