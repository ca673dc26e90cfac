# The SIMD / cache-aware implementation of the same interfaces. Depends on include/sca only
# (and threads: the "optimized-2core" pipeline's pinned worker).
find_package(Threads REQUIRED)
file(GLOB_RECURSE SCA_OPTIMIZED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SCA_OPTIMIZED_SOURCES)
  sca_add_part(sca_optimized SOURCES ${SCA_OPTIMIZED_SOURCES} DEPS Threads::Threads)
endif()
