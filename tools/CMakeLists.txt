# The `sca` command-line program.
file(GLOB SCA_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sca_cli ${SCA_TOOL_SOURCES})
set_target_properties(sca_cli PROPERTIES OUTPUT_NAME sca RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
sca_part_includes(sca_cli tools)  # the library and tools/ only
target_link_libraries(sca_cli PRIVATE sca)
install(TARGETS sca_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
