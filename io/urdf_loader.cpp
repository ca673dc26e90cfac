// URDF -> Kinematics. urdfdom parses the values; tinyxml2 reports malformed XML with its line,
// and gives the file order of joints (urdfdom keeps joints in a name-sorted map).
#include <cmath>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "sca/errors.hpp"
#include "io/loaders.hpp"

namespace sca::detail {
namespace {

/// Collects urdfdom's console_bridge messages so that a rejected file's reason reaches the user.
class CaptureOutput : public console_bridge::OutputHandler {
 public:
  CaptureOutput() { console_bridge::useOutputHandler(this); }
  ~CaptureOutput() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages_ += (messages_.empty() ? "" : "; ") + text;
  }
  /// urdfdom logs some rejected elements as errors and still returns a model: any error fails.
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

struct ElementLines {
  std::map<std::string, int> link, joint;
  std::vector<std::string> joint_order;                      // file order
  std::map<std::string, std::vector<int>> collision_lines;   // per link, file order
};

ElementLines scanXml(const std::filesystem::path& file) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLError err = doc.LoadFile(file.c_str());
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
    throw ModelError(file.string() + ": cannot open the URDF file");
  if (err != tinyxml2::XML_SUCCESS)
    throw ModelError(file.string() + ":" + std::to_string(doc.ErrorLineNum()) + ": malformed XML: " + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(file.string() + ": no <robot> element (is this a URDF file?)");
  ElementLines lines;
  for (auto* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    const std::string tag = e->Name();
    if (!name) continue;
    if (tag == "link") {
      lines.link[name] = e->GetLineNum();
      for (auto* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision"))
        lines.collision_lines[name].push_back(c->GetLineNum());
    } else if (tag == "joint") {
      lines.joint[name] = e->GetLineNum();
      lines.joint_order.push_back(name);
    }
  }
  return lines;
}

}  // namespace

UrdfContents readUrdf(const std::filesystem::path& file) {
  const ElementLines lines = scanXml(file);
  const std::string f = file.string();
  auto at = [&](const std::map<std::string, int>& m, const std::string& name) {
    const auto it = m.find(name);
    return f + ":" + (it == m.end() ? std::string("?") : std::to_string(it->second));
  };

  urdf::ModelInterfaceSharedPtr urdf;
  {
    CaptureOutput capture;
    try {
      urdf = urdf::parseURDFFile(f);
    } catch (const std::exception& e) {
      throw ModelError(f + ": urdfdom rejected the file: " + e.what());
    }
    if (!urdf || !capture.messages().empty()) {
      throw ModelError(f + ": urdfdom rejected the file" +
                       (capture.messages().empty() ? std::string() : ": " + capture.messages()));
    }
  }

  UrdfContents out;
  out.robot_name = urdf->getName();
  Kinematics& k = out.kinematics;

  // Children in file order of their joints: the depth-first order is then the natural reading
  // order of the file.
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> children;
  for (const std::string& jname : lines.joint_order) {
    const auto joint = urdf->getJoint(jname);
    if (joint) children[joint->parent_link_name].push_back(joint);
  }

  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw ModelError(f + ": the URDF has no root link");

  auto addLink = [&](const urdf::Link& ul, JointIndex parent_joint) {
    Link link;
    link.name = ul.name;
    link.parent_joint = parent_joint;
    if (ul.inertial) {
      const urdf::Inertial& in = *ul.inertial;
      const Eigen::Isometry3d X_LI = toIsometry(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!std::isfinite(in.mass) || !I_I.allFinite() || !X_LI.matrix().allFinite())
        throw ModelError(at(lines.link, ul.name) + ": link '" + ul.name + "': <inertial> has a non-finite number");
      if (in.mass < 0.0) throw ModelError(at(lines.link, ul.name) + ": link '" + ul.name + "': negative mass");
      link.inertia.mass = in.mass;
      link.inertia.p_L_com = X_LI.translation();
      link.inertia.I_com_L = X_LI.linear() * I_I * X_LI.linear().transpose();
      if (in.mass > 0.0) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_I);
        const Eigen::Vector3d m = eig.eigenvalues();
        const double tol = 1e-9 * std::max(1.0, m.cwiseAbs().maxCoeff());
        if (m.minCoeff() < -tol || m[0] + m[1] < m[2] - tol)
          throw ModelError(at(lines.link, ul.name) + ": link '" + ul.name +
                           "': rotational inertia is not physically valid (must be positive semi-definite "
                           "and satisfy the triangle inequality)");
      }
    }
    k.links.push_back(link);
    return static_cast<LinkIndex>(k.links.size() - 1);
  };

  // Depth-first traversal with an explicit stack (file order of children preserved).
  addLink(*root, kNoIndex);
  struct Pending {
    urdf::JointConstSharedPtr joint;
    LinkIndex parent;
  };
  std::vector<Pending> stack;
  auto pushChildren = [&](const std::string& link_name, LinkIndex index) {
    const auto it = children.find(link_name);
    if (it == children.end()) return;
    for (auto j = it->second.rbegin(); j != it->second.rend(); ++j) stack.push_back({*j, index});
  };
  pushChildren(root->name, 0);
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    const urdf::Joint& uj = *p.joint;
    const std::string where = at(lines.joint, uj.name) + ": joint '" + uj.name + "'";
    Joint joint;
    joint.name = uj.name;
    joint.parent_link = p.parent;
    joint.X_PJ = toIsometry(uj.parent_to_joint_origin_transform);
    if (!joint.X_PJ.matrix().allFinite()) throw ModelError(where + ": <origin> has a non-finite number");
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kRevolute; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      default:
        throw ModelError(where + ": joint type is not supported (sca takes revolute, continuous, prismatic, fixed)");
    }
    if (joint.type != JointType::kFixed) {
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!axis.allFinite()) throw ModelError(where + ": <axis> has a non-finite number");
      if (axis.norm() < 1e-12) throw ModelError(where + ": <axis> has zero length");
      joint.axis_J = axis.normalized();
      joint.q_index = static_cast<std::int32_t>(k.joint_of_dof.size());
      k.joint_of_dof.push_back(static_cast<JointIndex>(k.joints.size()));
      if (uj.limits && uj.type != urdf::Joint::CONTINUOUS) {
        joint.lower = uj.limits->lower;
        joint.upper = uj.limits->upper;
        if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper))
          throw ModelError(where + ": <limit> has a non-finite number");
        if (joint.lower > joint.upper) throw ModelError(where + ": <limit> lower > upper");
      }
      if (uj.limits) {
        if (std::isnan(uj.limits->velocity) || std::isnan(uj.limits->effort))
          throw ModelError(where + ": <limit> has a non-finite number");
        if (uj.limits->velocity > 0.0) joint.velocity_limit = uj.limits->velocity;
        if (uj.limits->effort > 0.0) joint.effort_limit = uj.limits->effort;
      }
      if (uj.mimic) joint.mimics = uj.mimic->joint_name;
    }
    const urdf::LinkConstSharedPtr child = urdf->getLink(uj.child_link_name);
    if (!child) throw ModelError(where + ": child link '" + uj.child_link_name + "' does not exist");
    const auto joint_index = static_cast<JointIndex>(k.joints.size());
    joint.child_link = static_cast<LinkIndex>(k.links.size());
    k.joints.push_back(joint);
    k.links[p.parent].child_joints.push_back(joint_index);
    const LinkIndex child_index = addLink(*child, joint_index);
    pushChildren(child->name, child_index);
  }
  if (k.links.size() != urdf->links_.size())
    throw ModelError(f + ": the links do not form one tree (" + std::to_string(urdf->links_.size()) +
                     " links, " + std::to_string(k.links.size()) + " reachable from the root '" + root->name + "')");

  // Collision elements, for links the SSV file does not cover.
  for (const Link& link : k.links) {
    const urdf::LinkConstSharedPtr ul = urdf->getLink(link.name);
    const auto line_it = lines.collision_lines.find(link.name);
    for (std::size_t c = 0; c < ul->collision_array.size(); ++c) {
      const urdf::Collision& uc = *ul->collision_array[c];
      if (!uc.geometry) continue;
      UrdfCollision col;
      col.link = link.name;
      col.name = uc.name;
      col.line = (line_it != lines.collision_lines.end() && c < line_it->second.size()) ? line_it->second[c] : 0;
      col.X_LG = toIsometry(uc.origin);
      switch (uc.geometry->type) {
        case urdf::Geometry::SPHERE: {
          col.shape = UrdfCollision::Shape::kSphere;
          col.size.x() = static_cast<const urdf::Sphere&>(*uc.geometry).radius;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*uc.geometry);
          col.shape = UrdfCollision::Shape::kCylinder;
          col.size = Eigen::Vector3d(cyl.radius, cyl.length, 0.0);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*uc.geometry);
          col.shape = UrdfCollision::Shape::kBox;
          col.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
          break;
        }
        case urdf::Geometry::MESH: {
          col.shape = UrdfCollision::Shape::kMesh;
          col.mesh_file = static_cast<const urdf::Mesh&>(*uc.geometry).filename;
          break;
        }
      }
      out.collisions.push_back(col);
    }
  }
  return out;
}

}  // namespace sca::detail
