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

# `sca view`'s data and errors (tests/view_cli_test.cpp runs the binary, reads data.js as JSON).
if(TARGET view_cli_test)
  add_dependencies(view_cli_test sca_cli)
  target_compile_definitions(view_cli_test PRIVATE SCA_CLI="$<TARGET_FILE:sca_cli>")
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(view_cli_test PRIVATE nlohmann_json::nlohmann_json)
endif()

# A separate project builds against the installed package.
add_test(NAME consumer_project
         COMMAND ${CMAKE_COMMAND} -DSCA_BINARY_DIR=${PROJECT_BINARY_DIR} -DSCA_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCA_SANITIZE=${SCA_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS integration TIMEOUT 300)

# The viewer of `sca view` in headless Chromium (tests/viewer/browser_test.cjs; skipped, status 77,
# when Debian's chromium is missing; not registered without node, see viewer/CMakeLists.txt).
if(TARGET sca_viewer)
  add_test(NAME viewer_browser
           COMMAND ${SCA_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.cjs
                   $<TARGET_FILE:sca_cli> ${PROJECT_BINARY_DIR}/viewer/node_modules ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
  set_tests_properties(viewer_browser PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)
else()
  add_test(NAME viewer_browser COMMAND sh -c "echo 'SKIPPED: node/npm missing, the viewer was not built (scripts/install-deps.sh installs them)'; exit 77")
  set_tests_properties(viewer_browser PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
endif()
