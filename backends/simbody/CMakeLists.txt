# Simbody 3.7 dynamics backend. <Simbody.h> is included only here.
# Debian's Simbody is built without NDEBUG; a translation unit that includes its headers with
# -DNDEBUG sees another object layout and crashes in realizeTopology (DESIGN.md, Pitfalls).
file(GLOB SCA_SIMBODY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_SIMBODY_SOURCES)
  sca_add_part(sca_simbody SOURCES ${SCA_SIMBODY_SOURCES} DEPS SimTKsimbody SimTKmath SimTKcommon)
  target_include_directories(sca_simbody PRIVATE ${Simbody_INCLUDE_DIR})
  target_compile_options(sca_simbody PRIVATE -UNDEBUG)
endif()
