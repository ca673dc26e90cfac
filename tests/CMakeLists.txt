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

# The command-line program: exit codes and messages (tests/cli_test.cpp runs the binary).
if(TARGET cli_test)
  add_dependencies(cli_test sca_cli)
  target_compile_definitions(cli_test PRIVATE SCA_CLI="$<TARGET_FILE:sca_cli>")
endif()

# A separate project builds against the installed package.
add_test(NAME consumer_project
         COMMAND ${CMAKE_COMMAND} -DSCA_BINARY_DIR=${PROJECT_BINARY_DIR} -DSCA_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCA_SANITIZE=${SCA_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS integration TIMEOUT 300)

# The MJCF reader against MuJoCo (tests/mjcf_mujoco_test.cpp): Debian's libmujoco-dev is a test
# dependency only; without it the test reports itself skipped.
find_package(mujoco QUIET)
if(TARGET mjcf_mujoco_test)
  if(mujoco_FOUND)
    target_link_libraries(mjcf_mujoco_test PRIVATE mujoco::mujoco)
    target_compile_definitions(mjcf_mujoco_test PRIVATE SCA_HAVE_MUJOCO=1)
  else()
    message(STATUS "libmujoco not found: mjcf_mujoco_test will be skipped")
    target_compile_definitions(mjcf_mujoco_test PRIVATE SCA_HAVE_MUJOCO=0)
  endif()
endif()
