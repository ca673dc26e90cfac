# FCL 0.7 distance backends. <fcl/...> is included only here.
file(GLOB SCA_FCL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_FCL_SOURCES)
  sca_add_part(sca_fcl SOURCES ${SCA_FCL_SOURCES} DEPS fcl SEES backends/fcl src/registry.hpp)
endif()
