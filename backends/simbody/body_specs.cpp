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

std::vector<BodySpec> mergeFixedBodies(const std::vector<BodySpec>& bodies) {
  // Group root of each link and the link's pose in its root's frame.
  std::vector<int> root(bodies.size(), 0), merged_index(bodies.size(), -1);
  std::vector<Eigen::Isometry3d> X_RL(bodies.size(), Eigen::Isometry3d::Identity());
  std::vector<BodySpec> out;
  out.push_back(bodies[0]);
  merged_index[0] = 0;
  for (std::size_t k = 1; k < bodies.size(); ++k) {
    const BodySpec& b = bodies[k];
    if (b.joint == BodySpec::Joint::kFixed) {
      root[k] = root[b.parent];
      X_RL[k] = X_RL[b.parent] * b.X_PJ;  // a fixed joint: X_PL = X_PJ
    } else {
      root[k] = static_cast<int>(k);
      BodySpec m = b;
      m.parent = merged_index[root[b.parent]];
      m.X_PJ = X_RL[b.parent] * b.X_PJ;  // joint frame in the parent group's root frame
      m.mass = 0.0;
      m.p_L_com.setZero();
      m.I_com_L.setZero();
      merged_index[k] = static_cast<int>(out.size());
      out.push_back(m);
    }
  }
  // Combine mass properties into each root: m = sum m_i, c = sum m_i c_i / m,
  // I_c = sum R_i I_i R_i^T + m_i ((c_i - c)^T (c_i - c) 1 - (c_i - c)(c_i - c)^T).
  std::vector<double> mass(out.size(), 0.0);
  std::vector<Eigen::Vector3d> first_moment(out.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const int r = merged_index[root[k]];
    mass[r] += bodies[k].mass;
    first_moment[r] += bodies[k].mass * (X_RL[k] * bodies[k].p_L_com);
  }
  for (std::size_t r = 0; r < out.size(); ++r) {
    out[r].mass = mass[r];
    out[r].p_L_com = mass[r] > 0.0 ? Eigen::Vector3d(first_moment[r] / mass[r]) : Eigen::Vector3d::Zero();
  }
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    BodySpec& m = out[merged_index[root[k]]];
    const Eigen::Matrix3d R = X_RL[k].linear();
    const Eigen::Vector3d c = X_RL[k] * bodies[k].p_L_com - m.p_L_com;
    m.I_com_L += R * bodies[k].I_com_L * R.transpose() +
                 bodies[k].mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  return out;
}

}  // namespace sca::simtk
