// sca pose MODEL [--config NAME | --q ...] [--json]: every volume in the world frame (2).
#include <iomanip>

#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

int runPose(const ParsedArgs& args, std::ostream& out) {
  const Model model = loadModel(args.positional[0], loadOptions(args));
  const Eigen::VectorXd q = selectConfiguration(model, args);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  computeLinkPoses(model, q, X_WL);
  const bool json = args.has("json");
  JsonWriter j(out);
  if (json) j.beginObject().key("volumes").beginArray();
  for (const CollisionVolume& v : model.volumes) {
    const std::string& link = model.kinematics.links[v.link].name;
    if (json) {
      j.beginObject().field("name", v.name).field("link", link).field("radius", v.radius);
      j.key("points_world").beginArray();
      for (const auto& p : v.p_L) j.value(Eigen::VectorXd(X_WL[v.link] * p));
      j.endArray().endObject();
    } else {
      out << v.name << "  (link " << link << ", r = " << v.radius << " m)\n";
      for (const auto& p : v.p_L) {
        const Eigen::Vector3d p_W = X_WL[v.link] * p;
        out << std::fixed << std::setprecision(4) << "    " << std::setw(9) << p_W.x() << " " << std::setw(9)
            << p_W.y() << " " << std::setw(9) << p_W.z() << "\n";
      }
    }
  }
  if (json) j.endArray().endObject(), out << "\n";
  return 0;
}

std::vector<OptionSpec> poseOptions() {
  auto o = configurationOptions();
  o.push_back({"json", "", "machine-readable output"});
  return o;
}

const Registrar kPose{Command{
    "pose",
    "every volume's link, radius and world-frame generating points at a configuration (2)",
    {"MODEL"},
    poseOptions(),
    "Without --config or --q the configuration is q = 0.\n"
    "JSON: {\"volumes\":[{\"name\",\"link\",\"radius\",\"points_world\":[[x,y,z],...]}]}",
    runPose}};

}  // namespace
}  // namespace sca::cli
