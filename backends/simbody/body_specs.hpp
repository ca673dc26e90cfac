#pragma once
// Internal to the Simbody backend (C++20 side, no Simbody header): sca's kinematic tree as the
// body list that simtk::System and simtk::Simulator build their MultibodySystem from.

#include <vector>

#include "backends/simbody/simtk_system.hpp"
#include "sca/model.hpp"

namespace sca::simtk {

/// One BodySpec per link, in the model's depth-first link order.
std::vector<BodySpec> bodySpecs(const Model& model);

/// The same dynamics with fewer bodies, for simulation: every link hanging on its parent by a
/// fixed joint is merged into that parent (mass, COM and inertia combined), so that only the
/// root and links with a movable joint remain, and bodies welded to the root are dropped (they
/// never move). Kinetic energy, M(q) and joint torques are unchanged; link indices are not
/// (BodySpec::parent refers to the merged list), q indices are.
std::vector<BodySpec> mergeFixedBodies(const std::vector<BodySpec>& bodies);

}  // namespace sca::simtk
