# The `sca` command-line program.
file(GLOB SCA_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sca_cli ${SCA_TOOL_SOURCES})
set_target_properties(sca_cli PROPERTIES OUTPUT_NAME sca RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
sca_part_includes(sca_cli tools)  # the library and tools/ only
target_link_libraries(sca_cli PRIVATE sca)
install(TARGETS sca_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `sca view`: reads run JSON with nlohmann-json, serves the page with cpp-httplib, finds the
# built viewer in the build tree (viewer/CMakeLists.txt) when it is not installed.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(sca_cli PRIVATE nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB)
if(SCA_VIEWER_DIST)
  target_compile_definitions(sca_cli PRIVATE SCA_VIEWER_BUILD_DIR="${SCA_VIEWER_DIST}")
endif()
