// Loads a model through the installed headers and library, runs forward kinematics, lists the
// registered backends and runs the README's per-cycle example (CycleInput views). Prints
// "consumer ok <dof> <volumes>" on success.
#include <iostream>
#include <vector>

#include <sca/distance.hpp>
#include <sca/dynamics.hpp>
#include <sca/kinematics.hpp>
#include <sca/model_io.hpp>
#include <sca/pipeline.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const sca::Model model = sca::loadModel(argv[1]);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  computeLinkPoses(model, Eigen::VectorXd::Zero(model.dof()), X_WL);
  for (const auto& b : sca::distanceBackends()) std::cout << "distance backend " << b.name << "\n";
  for (const auto& b : sca::dynamicsBackends()) std::cout << "dynamics backend " << b.name << "\n";
  auto cycle = sca::makePipeline(model, {"optimized"});
  sca::CycleOutput out = cycle->makeOutput();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof()), qd = Eigen::VectorXd::Zero(model.dof());
  const sca::CycleInput in{q, qd};
  if (cycle->step(in, out) == sca::CycleMode::kBrakesEngaged && out.reason != sca::StopReason::kGeometricDistance)
    return 3;
  std::cout << "consumer ok " << model.dof() << " " << model.volumes.size() << "\n";
  return 0;
}
