# All GoogleTest sources (tests/unit, tests/verification) build into one executable; every TEST is a CTest test.
include(GoogleTest)
file(GLOB IBOND_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp verification/*.cpp)
add_executable(ibond_tests ${IBOND_TEST_SOURCES})
target_link_libraries(ibond_tests PRIVATE ibond_lib GTest::gtest_main)
target_compile_definitions(ibond_tests PRIVATE IBOND_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(ibond_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)

# Further CTest tests (bad input, case regressions) are added by the files below.
file(GLOB IBOND_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${IBOND_TEST_CMAKE})
  include(${f})
endforeach()
