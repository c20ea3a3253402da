# tests/unit/campaign: the campaign tests run worker threads. Every one of them goes through the
# thread pool, so all are labelled 'threads' (the tsan preset runs that label). The command-line
# test of `crush campaign` is not: building the whole crush program under ThreadSanitizer would
# cost CI about as much as the rest of the suite, and the CLI adds no threading of its own.
find_package(Threads REQUIRED)
target_link_libraries(${_exe} PRIVATE Threads::Threads)

# The labels are added after catch_discover_tests has listed the tests (its list variable
# test_campaign_TESTS): a ctest include file appended at the end of this directory.
set(_crush_campaign_labels ${CMAKE_CURRENT_BINARY_DIR}/test_campaign_labels.cmake)
file(WRITE ${_crush_campaign_labels} [=[
foreach(_t IN LISTS test_campaign_TESTS)
  set_tests_properties("${_t}" PROPERTIES LABELS "unit;campaign;threads")
endforeach()
]=])
function(_crush_campaign_add_labels)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_crush_campaign_labels})
endfunction()
cmake_language(DEFER CALL _crush_campaign_add_labels)
