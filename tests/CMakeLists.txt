# GoogleTest suites: one executable per tests/*_test.cpp, all sharing tests/support/.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB SCA_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(sca_test_support OBJECT ${SCA_TEST_SUPPORT})
target_include_directories(sca_test_support PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sca_test_support PUBLIC sca GTest::gtest)
target_compile_definitions(sca_test_support PUBLIC
  SCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SCA_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB SCA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${SCA_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE sca_test_support GTest::gtest_main)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
