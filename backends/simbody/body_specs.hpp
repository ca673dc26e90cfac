#pragma once
// Internal to the Simbody backend (C++20 side, no Simbody header): sca's kinematic tree as the
// body list that simtk::System and simtk::Simulator build their MultibodySystem from.

#include <vector>

#include "backends/simbody/simtk_system.hpp"
#include "sca/model.hpp"

namespace sca::simtk {

/// One BodySpec per link, in the model's depth-first link order.
std::vector<BodySpec> bodySpecs(const Model& model);

}  // namespace sca::simtk
