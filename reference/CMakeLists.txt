# The clear implementation: readable, equation-cited, no tricks. Depends on include/sca only.
file(GLOB_RECURSE SCA_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_REFERENCE_SOURCES)
  sca_add_part(sca_reference SOURCES ${SCA_REFERENCE_SOURCES})
endif()
