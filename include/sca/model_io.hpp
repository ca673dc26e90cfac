#pragma once
/// @file
/// Loading a Model from files: URDF (urdfdom) for the tree and inertias, SRDF for excluded pairs
/// and named configurations, an SSV file (YAML) for volumes and avoidance parameters.

#include <filesystem>
#include <string>

#include "sca/model.hpp"

namespace sca {

struct LoadOptions {
  /// The SRDF to read instead of the one beside the URDF (empty: <stem>.srdf if it exists).
  std::filesystem::path srdf;
};

/// Load a model from a directory holding <name>.urdf and optionally <name>.srdf and
/// <name>.ssv.yaml, or from a path to a .urdf file whose siblings are found the same way
/// (<stem>.srdf, <stem>.ssv.yaml). Links without an SSV entry get volumes from their URDF
/// collision geometry (README.md, "Model format").
/// Excluded pairs: volumes on the same link; adjacent links (reason "Adjacent", adjacentLinkPairs
/// in exclusions.hpp): without an SRDF Adjacency::kRigidBodies, with one its disable_collisions
/// (their reasons first) and Adjacency::kLinks, the parent-child rule MoveIt's SRDFs list.
/// @throws ModelError naming the file, the element or line, and the problem.
Model loadModel(const std::filesystem::path& model_path, const LoadOptions& options = {});

/// Validate a hand-built model and fill its derived fields: checks the tree invariants of
/// Kinematics, finite numbers, unit axes, positive radii; computes checked_pairs from
/// excluded_pairs (pairs on the same link are always excluded). Used by loadModel and tests.
/// @throws ModelError with `origin` in the message.
void finalizeModel(Model& model, const std::string& origin);

}  // namespace sca
