#include "backends/simbody/body_specs.hpp"

namespace sca::simtk {

std::vector<BodySpec> bodySpecs(const Model& model) {
  const Kinematics& k = model.kinematics;
  std::vector<BodySpec> bodies(k.links.size());
  for (std::size_t l = 0; l < k.links.size(); ++l) {
    const Inertia& I = k.links[l].inertia;
    bodies[l].mass = I.mass;
    bodies[l].p_L_com = I.p_L_com;
    bodies[l].I_com_L = I.I_com_L;
  }
  for (const Joint& joint : k.joints) {
    BodySpec& b = bodies[joint.child_link];
    switch (joint.type) {
      case JointType::kFixed: b.joint = BodySpec::Joint::kFixed; break;
      case JointType::kRevolute: b.joint = BodySpec::Joint::kRevolute; break;
      case JointType::kPrismatic: b.joint = BodySpec::Joint::kPrismatic; break;
    }
    b.parent = joint.parent_link;
    b.X_PJ = joint.X_PJ;
    b.axis_J = joint.axis_J;
    b.q_index = joint.q_index;
  }
  return bodies;
}

}  // namespace sca::simtk
