#pragma once
// Internal: the three readers behind loadModel (model_io.cpp). Each throws ModelError whose
// message starts with "<file>:<line>:" where the line is known.

#include <filesystem>
#include <string>
#include <vector>

#include "sca/model.hpp"

namespace sca::detail {

/// A URDF <collision> element of a link, kept until the SSV file says whether it is needed.
struct UrdfCollision {
  std::string link;
  std::string name;  ///< the element's name attribute, may be empty
  int line = 0;
  enum class Shape { kSphere, kBox, kCylinder, kMesh } shape = Shape::kSphere;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< geometry frame in the link frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< sphere: (r,-,-); cylinder: (r, length, -); box: dims
  std::string mesh_file;
};

struct UrdfContents {
  std::string robot_name;
  Kinematics kinematics;
  std::vector<UrdfCollision> collisions;
};

/// Parse a URDF with urdfdom (semantics) and tinyxml2 (well-formedness, line numbers and the
/// file order of joints, which fixes the depth-first child order).
UrdfContents readUrdf(const std::filesystem::path& file);

/// Apply an SSV file: parameters, control modes, volumes. Links listed in the SSV file (or in
/// its ignore_urdf_collision list) do not get volumes from their URDF collision elements.
/// Returns the set of link names the SSV file covers.
std::vector<std::string> readSsv(const std::filesystem::path& file, Model& model);

/// Volumes converted from URDF collision geometry for every link not in `covered`.
void addUrdfVolumes(const std::filesystem::path& urdf_file, const std::vector<UrdfCollision>& collisions,
                    const std::vector<std::string>& covered, Model& model);

/// Apply an SRDF file: disable_collisions -> excluded volume pairs, group_state -> configurations.
void readSrdf(const std::filesystem::path& file, Model& model);

}  // namespace sca::detail
