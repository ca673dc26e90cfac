# Model validation, backend registries and the standard workload. Depends on include/sca only.
file(GLOB SCA_SRC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sca_add_part(sca_src SOURCES ${SCA_SRC_SOURCES} SEES src)
