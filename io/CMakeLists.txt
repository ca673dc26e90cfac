# Model input: URDF (urdfdom + tinyxml2 for line numbers), SRDF, SSV files (yaml-cpp), and the
# geometry conversion to swept-sphere volumes. Reads files, builds a sca::Model, never runs in the
# control cycle. Depends on include/sca and the model validation of src/ (finalizeModel).
file(GLOB SCA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sca_add_part(sca_io SOURCES ${SCA_IO_SOURCES}
  DEPS urdfdom::urdfdom_model yaml-cpp tinyxml2::tinyxml2 SEES io)
target_include_directories(sca_io PRIVATE ${urdfdom_INCLUDE_DIRS})
