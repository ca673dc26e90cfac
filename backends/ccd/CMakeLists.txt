# libccd 2.1 penetration backend. <ccd/...> is included only here.
file(GLOB SCA_CCD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_CCD_SOURCES)
  sca_add_part(sca_ccd SOURCES ${SCA_CCD_SOURCES} DEPS ccd
    SEES backends/ccd backends/fcl/core_geometry.hpp src/registry.hpp)
endif()
