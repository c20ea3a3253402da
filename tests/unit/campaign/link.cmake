# tests/unit/campaign: the campaign tests run worker threads. Every one of them goes through the
# thread pool, so all are labelled 'threads' (the tsan preset runs that label), and so is the
# command-line test of `crush campaign`.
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
  if(TEST "cli: test_campaign")
    set_tests_properties("cli: test_campaign" PROPERTIES LABELS "cli;threads")
  endif()
endfunction()
cmake_language(DEFER CALL _crush_campaign_add_labels)
