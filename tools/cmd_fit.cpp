// sca fit MODEL [--max-points K] [--out FILE.ssv.yaml]: the swept-sphere volumes fitted to the
// model's mesh links, as an SSV file the user can edit and commit.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "sca/errors.hpp"
#include "sca/mesh.hpp"
#include "sca/model_io.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

constexpr double kWrittenResolution = 1e-6;  // [m] coordinates are written rounded to this

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s == "-0.0" ? "0.0" : s;
}

/// The mesh hull's volume in the link frame, for the overhead comment.
double meshHullVolume(const CollisionVolume& v) {
  const TriangleMesh mesh = loadCollisionMesh(v.mesh_path, v.mesh_scale);
  std::vector<Eigen::Vector3d> p_L;
  for (const auto& p : mesh.vertices) p_L.push_back(v.X_LM * p);
  return convexHull(p_L).volume;
}

int runFit(const ParsedArgs& args, std::ostream& out) {
  LoadOptions options = loadOptions(args);
  if (const auto k = args.value("max-points")) {
    const Eigen::VectorXd value = parseVector(*k, 1, "--max-points");
    if (value[0] < 1 || value[0] > 8 || value[0] != std::floor(value[0]))
      throw UsageError("--max-points must be a whole number from 1 to 8 (got " + *k + ")");
    options.max_fit_points = static_cast<std::int32_t>(value[0]);
  }
  const Model model = loadModel(args.positional[0], options);
  std::string text = "# Swept-sphere volumes fitted by `sca fit` to the collision meshes of " + model.name + " (" +
                     model.sources.urdf.filename().string() + "), k <= " + std::to_string(options.max_fit_points) +
                     " points each.\n# Points are in the link frame [m]; each radius is rounded up so that the rounded points\n"
                     "# still contain every mesh vertex. Edit freely: an entry here replaces the link's mesh.\n"
                     "volumes:\n";
  int fitted = 0;
  for (const CollisionVolume& v : model.volumes) {
    if (v.source.rfind("fit:", 0) != 0) continue;
    ++fitted;
    const double volume = ssvVolume(v.p_L, v.radius);
    const double hull = meshHullVolume(v);
    char overhead[96];
    if (hull > 0.0)
      std::snprintf(overhead, sizeof overhead, "volume %.4g m^3 = %.2f x the mesh hull's %.4g m^3", volume, volume / hull, hull);
    else
      std::snprintf(overhead, sizeof overhead, "volume %.4g m^3 (the mesh is flat)", volume);
    const double radius = std::ceil((v.radius + 2.0 * kWrittenResolution) / kWrittenResolution) * kWrittenResolution;
    text += "  # " + v.source.substr(4) + ": " + std::to_string(v.p_L.size()) + " points, " + overhead + "\n";
    text += "  - name: " + v.name + "\n    link: " + model.kinematics.links[v.link].name + "\n    radius: " + number(radius) +
            "\n    points: [";
    for (std::size_t i = 0; i < v.p_L.size(); ++i)
      text += (i ? ", [" : "[") + number(v.p_L[i].x()) + ", " + number(v.p_L[i].y()) + ", " + number(v.p_L[i].z()) + "]";
    text += "]\n";
  }
  if (fitted == 0) text += "  []  # the model has no mesh links without an SSV entry\n";
  if (const auto file = args.value("out")) {
    std::ofstream f(*file);
    if (!f) throw UsageError("cannot write --out " + *file);
    f << text;
    out << "wrote " << fitted << " fitted volumes to " << *file << "\n";
  } else {
    out << text;
  }
  return 0;
}

std::vector<OptionSpec> fitOptions() {
  std::vector<OptionSpec> o = {{"max-points", "K", "at most K generating points per volume, 1..8 (default 8)"},
                               {"out", "FILE.ssv.yaml", "write the SSV file there (default: standard output)"}};
  for (auto& m : modelOptions()) o.push_back(m);
  return o;
}

const Registrar kFit{Command{
    "fit",
    "fit swept-sphere volumes to the model's collision meshes and write them as an SSV file",
    {"MODEL"},
    fitOptions(),
    "Each mesh link without an SSV entry gets the volume of smallest size found, for k = 1..K\n"
    "generating points, that contains every vertex of the mesh's convex hull (the smallest k within\n"
    "5 % of the best volume is kept). Copy the output next to the URDF as <name>.ssv.yaml to use it.",
    runFit}};

}  // namespace
}  // namespace sca::cli
