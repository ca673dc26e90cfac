// loadModel: find the files, read URDF, SSV, check inertias, URDF volumes (meshes fitted), SRDF,
// then validate (finalizeModel).
#include "sca/model_io.hpp"

#include <algorithm>
#include <stdexcept>

#include "sca/errors.hpp"
#include "io/loaders.hpp"

namespace sca {
namespace {

namespace fs = std::filesystem;

/// The .urdf files of a directory; when it holds none, those anywhere below it (a copied ROS
/// package tree such as models/erd_panda/example-robot-data/robots/panda_description/urdf/).
std::vector<fs::path> urdfFilesIn(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".urdf") found.push_back(e.path());
  if (!found.empty()) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().extension() == ".urdf") found.push_back(e.path());
  return found;
}

/// <stem>.srdf beside the URDF, else in ../srdf/ of a ROS description package (<stem>.srdf, or
/// the only .srdf there).
fs::path findSrdf(const fs::path& urdf) {
  const fs::path beside = urdf.parent_path() / (urdf.stem().string() + ".srdf");
  if (fs::exists(beside)) return beside;
  const fs::path dir = urdf.parent_path().parent_path() / "srdf";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  if (fs::exists(dir / (urdf.stem().string() + ".srdf"))) return dir / (urdf.stem().string() + ".srdf");
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".srdf") found.push_back(e.path());
  return found.size() == 1 ? found.front() : fs::path();
}

ModelSources locate(const fs::path& path) {
  ModelSources s;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const fs::path dir = fs::weakly_canonical(path, ec);
    const std::string stem = dir.filename().string();
    s.urdf = dir / (stem + ".urdf");
    if (!fs::exists(s.urdf)) {
      const std::vector<fs::path> found = urdfFilesIn(dir);
      if (found.size() != 1)
        throw ModelError(path.string() + ": model directory must hold " + stem + ".urdf" +
                         (found.empty() ? std::string(" (no .urdf file found)") : std::string(" (several .urdf files, none named so)")));
      s.urdf = found.front();
    }
  } else if (fs::exists(path, ec)) {
    if (path.extension() != ".urdf") throw ModelError(path.string() + ": expected a model directory or a .urdf file");
    s.urdf = path;
  } else {
    throw ModelError(path.string() + ": no such model directory or file");
  }
  const fs::path base = s.urdf.parent_path() / s.urdf.stem();
  s.srdf = findSrdf(s.urdf);
  s.ssv = base.string() + ".ssv.yaml";
  if (!fs::exists(s.ssv)) s.ssv.clear();
  return s;
}

}  // namespace

Model loadModel(const fs::path& model_path, const LoadOptions& options) {
  if (options.max_fit_points < 1) throw std::invalid_argument("loadModel: max_fit_points must be >= 1");
  Model model;
  model.sources = locate(model_path);
  detail::UrdfContents urdf = detail::readUrdf(model.sources.urdf);
  model.name = urdf.robot_name;
  model.kinematics = std::move(urdf.kinematics);
  detail::SsvContents ssv;
  if (!model.sources.ssv.empty()) ssv = detail::readSsv(model.sources.ssv, model);
  detail::applyInertiaPolicy(model.sources.urdf, urdf.link_lines, options.strict_inertia || ssv.strict_inertia, model);
  // Volumes from URDF geometry go after the SSV ones, link by link.
  detail::UrdfVolumeOptions volume_options{
      detail::makeMeshResolver(model.sources.urdf, options.package_path, options.use_environment),
      options.max_fit_points, options.fit_seed};
  detail::addUrdfVolumes(model.sources.urdf, urdf.collisions, ssv.covered, volume_options, model);
  if (!model.sources.srdf.empty()) detail::readSrdf(model.sources.srdf, model);
  std::string origin = model.sources.urdf.string();
  if (!model.sources.ssv.empty()) origin += " + " + model.sources.ssv.filename().string();
  if (!model.sources.srdf.empty()) origin += " + " + model.sources.srdf.filename().string();
  finalizeModel(model, origin);
  return model;
}

}  // namespace sca
