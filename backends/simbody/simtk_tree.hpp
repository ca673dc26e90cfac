#pragma once
// Internal to the Simbody backend, Simbody side only (included by simtk_*.cpp, compiled as C++17
// without NDEBUG): sca's tree as Simbody mobilized bodies, shared by the dynamics backend
// (simtk_system.cpp) and the forward-dynamics simulator (simtk_simulator.cpp).
#include <vector>

#include "backends/simbody/simtk_headers.hpp"
#include "backends/simbody/simtk_system.hpp"

namespace sca::simtk {

/// The mobilized bodies of sca's tree; see simtk_system.cpp for the mapping.
struct Tree {
  std::vector<SimTK::MobilizedBodyIndex> body_of_link;  ///< Ground for the root link
  std::vector<SimTK::MobilizedBody> mobod_of_dof;       ///< the body each sca dof moves
};

/// Adds one mobilized body per non-root link to `matter` (before realizeTopology).
Tree addTree(SimTK::SimbodyMatterSubsystem& matter, const std::vector<BodySpec>& bodies, int dof);

/// sca dof -> Simbody QIndex / UIndex, after realizeModel.
/// @throws std::invalid_argument when the mobilities do not map one to one onto the dofs.
void mapDofs(const SimTK::State& state, const Tree& tree, int dof, std::vector<SimTK::QIndex>& q_of_dof,
             std::vector<SimTK::UIndex>& u_of_dof);

}  // namespace sca::simtk
