#pragma once
/// @file
/// Loading a Model from files: URDF (urdfdom) for the tree and inertias, SRDF for excluded pairs
/// and named configurations, an SSV file (YAML) for volumes and avoidance parameters.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sca/model.hpp"

namespace sca {

/// Load a model from a directory holding <name>.urdf and optionally <name>.srdf and
/// <name>.ssv.yaml, or from a path to a .urdf file whose siblings are found the same way
/// (<stem>.srdf, <stem>.ssv.yaml). Links without an SSV entry get volumes from their URDF
/// collision geometry (README.md, "Model format").
/// @throws ModelError naming the file, the element or line, and the problem.
Model loadModel(const std::filesystem::path& model_path);

/// Choices a command line can make about how a model file is read.
struct LoadOptions {
  /// MJCF: the geom groups that are collision geometry, overriding the SSV file's
  /// `collision_groups` and the contype/conaffinity selection (README.md, "MJCF").
  std::optional<std::vector<int>> mjcf_collision_groups;
};

/// As above; a directory may hold <name>.xml (MJCF) instead of <name>.urdf, and a path may name
/// a .xml file. The SRDF and SSV sidecars are found the same way for both formats.
Model loadModel(const std::filesystem::path& model_path, const LoadOptions& options);

/// Validate a hand-built model and fill its derived fields: checks the tree invariants of
/// Kinematics, finite numbers, unit axes, positive radii; computes checked_pairs from
/// excluded_pairs (pairs on the same link are always excluded). Used by loadModel and tests.
/// @throws ModelError with `origin` in the message.
void finalizeModel(Model& model, const std::string& origin);

}  // namespace sca
