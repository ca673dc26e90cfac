#pragma once
// Synthetic robots for the growth benchmark (issue 11): a humanoid-like tree whose number of
// volumes, and so of checked pairs (about V^2 / 2), grows with the number of arms and fingers.
//
// Generator: a torso of 3 revolute links (capsules) with a head (4-point hull), on a fixed
// world. `arms` arms around the torso (shoulders evenly spaced in azimuth, at two heights
// alternately), each 7 revolute links (capsules, radii tapering 0.07 -> 0.05 m), a hand (8-point
// box, r = 1 cm) and `fingers` fingers of 3 revolute phalanges (capsules, r = 1 cm). Volume
// pairs on adjacent links (parent and child) are excluded, as an SRDF "Adjacent" would. Masses
// and inertias: solid cylinders of the capsule's size, 1 kg/dm^3. Configurations "home" (arms
// down) and "arms_crossed" (every arm swung forward and across the chest), so the entangling
// trajectory of trajectory.hpp brings the arms and fingers together in front of the torso.

#include <string>

#include "sca/model.hpp"

namespace sca::bench {

/// @throws ModelError only on a bug of the generator (finalizeModel validates the result).
Model syntheticHumanoid(int arms, int fingers);

/// The (arms, fingers) steps of the growth benchmark: about 100 to 5,000 checked pairs.
struct GrowthStep {
  int arms, fingers;
};
inline constexpr GrowthStep kGrowthSteps[] = {{1, 1}, {2, 0}, {2, 2}, {2, 5}, {3, 5}, {4, 5}, {4, 6}};

}  // namespace sca::bench
