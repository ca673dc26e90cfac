// loadModel: find the files, read URDF, SSV, URDF volumes, SRDF, then validate (finalizeModel).
#include "sca/model_io.hpp"

#include <algorithm>

#include "sca/errors.hpp"
#include "sca/exclusions.hpp"
#include "io/loaders.hpp"

namespace sca {
namespace {

ModelSources locate(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  ModelSources s;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const fs::path dir = fs::weakly_canonical(path, ec);
    const std::string stem = dir.filename().string();
    s.urdf = dir / (stem + ".urdf");
    if (!fs::exists(s.urdf)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".urdf") found.push_back(e.path());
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
  s.srdf = base.string() + ".srdf";
  s.ssv = base.string() + ".ssv.yaml";
  if (!fs::exists(s.srdf)) s.srdf.clear();
  if (!fs::exists(s.ssv)) s.ssv.clear();
  return s;
}

}  // namespace

Model loadModel(const std::filesystem::path& model_path, const LoadOptions& options) {
  Model model;
  model.sources = locate(model_path);
  if (!options.srdf.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(options.srdf, ec))
      throw ModelError(options.srdf.string() + ": no such SRDF file");
    model.sources.srdf = options.srdf;
  }
  detail::UrdfContents urdf = detail::readUrdf(model.sources.urdf);
  model.name = urdf.robot_name;
  model.kinematics = std::move(urdf.kinematics);
  std::vector<std::string> covered;
  if (!model.sources.ssv.empty()) covered = detail::readSsv(model.sources.ssv, model);
  // Volumes from URDF geometry go after the SSV ones, link by link.
  detail::addUrdfVolumes(model.sources.urdf, urdf.collisions, covered, model);
  // Adjacent links are not checked (README.md, "Pairs that are not checked"): with an SRDF, its
  // pairs (their reasons first) and MoveIt's parent-child adjacency; without one, adjacency of
  // rigid bodies.
  if (!model.sources.srdf.empty()) detail::readSrdf(model.sources.srdf, model);
  const Adjacency rule = model.sources.srdf.empty() ? Adjacency::kRigidBodies : Adjacency::kLinks;
  for (const auto& [a, b] : adjacentLinkPairs(model, rule)) excludeLinkPair(model, a, b, "Adjacent");
  std::string origin = model.sources.urdf.string();
  if (!model.sources.ssv.empty()) origin += " + " + model.sources.ssv.filename().string();
  if (!model.sources.srdf.empty()) origin += " + " + model.sources.srdf.filename().string();
  finalizeModel(model, origin);
  return model;
}

}  // namespace sca
