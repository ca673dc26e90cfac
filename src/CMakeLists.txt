# Model validation, backend registries, the standard workload and the cycle frame.
# Depends on include/sca only.
file(GLOB SCA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sca_add_part(sca_core SOURCES ${SCA_CORE_SOURCES})
