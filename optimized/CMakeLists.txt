# The SIMD / cache-aware implementation of the same interfaces. Sees include/sca, core/, itself
# and the registry; never reference/.
file(GLOB_RECURSE SCA_OPTIMIZED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_OPTIMIZED_SOURCES)
  sca_add_part(sca_optimized SOURCES ${SCA_OPTIMIZED_SOURCES} SEES optimized core src/registry.hpp)
endif()
