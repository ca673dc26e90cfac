#pragma once
// Reading the output of `sca simulate ... --out DIR` (the run-output contract in README.md,
// "Viewer"): DIR/summary.json, one pair CSV and one trajectory CSV per run.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sca/model.hpp"

namespace sca::cli {

/// One column group `<volume_a>|<volume_b>:<field>` of a run's pair CSV.
struct RunPairSeries {
  VolumeIndex volume_a = kNoIndex, volume_b = kNoIndex;
  std::vector<double> d, F_rep, F_damp;  ///< per CSV row [m], [N], [N]
  std::vector<std::string> action;       ///< per CSV row, sca::toString(PairAction)
};

struct RunRecord {
  std::string scenario;
  double zeta = 0.0;
  std::string min_distance_pair_a, min_distance_pair_b;  ///< volume names, may be empty
  std::string crucial_pair_a, crucial_pair_b;  ///< summary "crucial_pair" (Fig. 8's pair), may be empty
  double min_distance = 0.0;
  std::vector<double> time;             ///< pair CSV rows [s]
  std::vector<double> kinetic_energy;   ///< [J]
  std::vector<RunPairSeries> pairs;
  std::vector<double> trajectory_time;  ///< trajectory CSV rows [s]
  std::vector<Eigen::VectorXd> q;       ///< measured q per trajectory row, model q order
};

struct RunData {
  std::filesystem::path dir;
  std::string model_name;
  std::vector<RunRecord> runs;
};

/// Read DIR/summary.json and every run's CSVs. Checks that the run is of `model`: summary
/// "model" equals model.name, "joints" (when present) equals the model's joints in q order,
/// pair columns name volumes of the model.
/// @throws ModelError naming the file (and line for CSVs) and the problem.
RunData readRun(const std::filesystem::path& dir, const Model& model);

}  // namespace sca::cli
