# Core: model types, model loading (URDF/SRDF/SSV), registries. Depends on include/sca only.
file(GLOB SCA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sca_add_part(sca_core SOURCES ${SCA_CORE_SOURCES}
  DEPS urdfdom::urdfdom_model yaml-cpp tinyxml2::tinyxml2)
target_include_directories(sca_core PRIVATE ${urdfdom_INCLUDE_DIRS})
