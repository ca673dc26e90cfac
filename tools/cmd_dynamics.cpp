// sca dynamics MODEL [--config NAME | --q ...] [--backend NAME] [--json]: mass matrix M(q) (18)
// and gravity torques g(q) (10), (32) from a dynamics backend.
#include <iomanip>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

int runDynamics(const ParsedArgs& args, std::ostream& out) {
  const Model model = loadModel(args.positional[0], loadOptions(args));
  const Eigen::VectorXd q = selectConfiguration(model, args);
  const std::string backend_name = args.value("backend").value_or("reference");
  // An unknown name throws std::invalid_argument: main reports it as a usage error (status 2).
  const std::unique_ptr<DynamicsBackend> backend = makeDynamicsBackend(backend_name, model);
  const auto n = model.dof();
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  setDynamicsConfiguration(model, q, X_WL, *backend);  // (2), handed to the backend as a cycle does
  backend->massMatrix(M);
  backend->gravityTorques(g);

  if (args.has("json")) {
    JsonWriter j(out);
    j.beginObject().field("backend", backend->name()).field("dof", n);
    j.key("M").matrixRows(M);
    j.key("g").value(g);
    j.endObject();
    out << "\n";
    return 0;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
  out << "model " << model.name << ": " << n << " dof, " << model.totalMass() << " kg, backend "
      << backend->name() << "\n";
  out << "M(q): eigenvalues in [" << std::scientific << std::setprecision(3) << eig.eigenvalues().minCoeff()
      << ", " << eig.eigenvalues().maxCoeff() << "], max asymmetry " << (M - M.transpose()).cwiseAbs().maxCoeff()
      << "\n";
  out << std::fixed << std::setprecision(4);
  out << "  " << std::left << std::setw(28) << "joint" << std::right << std::setw(12) << "q" << std::setw(12)
      << "M_ii" << std::setw(12) << "g_i" << "\n";
  for (std::int32_t i = 0; i < n; ++i) {
    const std::string& joint = model.kinematics.joints[model.kinematics.joint_of_dof[i]].name;
    out << "  " << std::left << std::setw(28) << joint << std::right << std::setw(12) << q[i] << std::setw(12)
        << M(i, i) << std::setw(12) << g[i] << "\n";
  }
  out << "|g| = " << g.norm() << " N m (torques that hold the robot still against gravity)\n";
  return 0;
}

std::vector<OptionSpec> dynamicsOptions() {
  auto o = configurationOptions();
  o.push_back({"backend", "NAME", "dynamics backend: reference (default), simbody"});
  o.push_back({"json", "", "machine-readable output"});
  return o;
}

const Registrar kDynamics{Command{
    "dynamics",
    "mass matrix M(q) (18) and gravity torques g(q) (32) from a dynamics backend",
    {"MODEL"},
    dynamicsOptions(),
    "Without --config or --q the configuration is q = 0. g holds the robot still: tau = M qdd + C qd + g.\n"
    "JSON: {\"backend\":NAME, \"dof\":n, \"M\":[[...],...] (rows, q order), \"g\":[...]}",
    runDynamics}};

}  // namespace
}  // namespace sca::cli
