# The clear implementation: readable, equation-cited, no tricks. Sees include/sca, core/, itself
# and the registry; never optimized/.
file(GLOB_RECURSE SCA_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_REFERENCE_SOURCES)
  sca_add_part(sca_reference SOURCES ${SCA_REFERENCE_SOURCES} SEES reference core src/registry.hpp)
endif()
