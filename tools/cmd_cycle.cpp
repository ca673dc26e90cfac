// sca cycle MODEL [--config NAME | --q ...] [--qd ...] [--distance-backend NAME]
//                 [--dynamics-backend NAME] [--implementation NAME] [--coupled] [--json]:
// one control cycle (steps 1-12), its mode, torques, admittance output and per-pair report.
#include <iomanip>

#include "sca/model_io.hpp"
#include "sca/pipeline.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

int runCycle(const ParsedArgs& args, std::ostream& out) {
  Model model = loadModel(args.positional[0], loadOptions(args));
  if (args.has("coupled")) model.params.coupled_reflected_mass = true;
  PipelineOptions options;
  if (auto v = args.value("implementation")) options.implementation = *v;
  if (auto v = args.value("distance-backend")) options.distance_backend = *v;
  if (auto v = args.value("dynamics-backend")) options.dynamics_backend = *v;
  options = resolveOptions(options);
  // An unknown name throws std::invalid_argument: main reports it as a usage error (status 2).
  const std::unique_ptr<Pipeline> pipeline = makePipeline(model, options);
  const Eigen::VectorXd q = selectConfiguration(model, args);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(model.dof());
  if (auto v = args.value("qd")) qd = parseVector(*v, model.dof(), "--qd");
  const CycleInput in{q, qd};
  CycleOutput result = pipeline->makeOutput();
  pipeline->step(in, result);

  const auto volumeName = [&](VolumeIndex v) { return v >= 0 ? model.volumes[v].name : std::string("-"); };
  if (args.has("json")) {
    JsonWriter j(out);
    j.beginObject();
    j.field("model", model.name).field("implementation", pipeline->name());
    j.field("distance_backend", options.distance_backend).field("dynamics_backend", options.dynamics_backend);
    j.field("coupled_reflected_mass", model.params.coupled_reflected_mass);
    j.field("mode", toString(result.mode)).field("reason", toString(result.reason));
    j.field("tau_coll", result.tau_coll).field("tau_cmd", result.tau_cmd).field("q_d", result.q_d);
    j.key("pairs").beginArray();
    for (std::size_t k = 0; k < result.n_pairs; ++k) {
      const PairReport& r = result.pairs[k];
      j.beginObject()
          .field("volume_a", volumeName(r.volume_a)).field("volume_b", volumeName(r.volume_b))
          .field("distance", r.distance).field("force", r.force).field("damping", r.damping)
          .field("reflected_mass_a", r.reflected_mass_a).field("reflected_mass_b", r.reflected_mass_b)
          .field("d_dot_a", r.d_dot_a).field("d_dot_b", r.d_dot_b)
          .field("e_pair", r.e_pair).field("d_ke", r.d_ke).field("d_os", r.d_os)
          .field("action", toString(r.action))
          .endObject();
    }
    j.endArray().endObject();
    out << "\n";
    return 0;
  }
  out << "mode    " << toString(result.mode) << "  (reason " << toString(result.reason) << ")\n";
  out << std::fixed << std::setprecision(4);
  out << "joint                          tau_coll [N m]   tau_cmd [N m]\n";
  for (std::int32_t i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.kinematics.joints[model.kinematics.joint_of_dof[i]];
    out << "  " << std::left << std::setw(28) << joint.name << std::right << std::setw(14) << result.tau_coll[i]
        << std::setw(16) << result.tau_cmd[i] << (joint.mode == ControlMode::kPosition ? "   (position)" : "") << "\n";
  }
  const std::vector<std::int32_t> pc = model.positionDofs();
  if (!pc.empty()) {
    out << "q_d (admittance (31)):";
    for (std::size_t k = 0; k < pc.size(); ++k) out << " " << result.q_d[static_cast<Eigen::Index>(k)];
    out << "\n";
  }
  out << result.n_pairs << " closest pairs (M = 0: immovable point):\n"
      << "  volume_a             volume_b               d [m]     F [N] c [N s/m]  M_a [kg]  M_b [kg] "
         "E_pair [J]  d_ke [m]  d_os [m]  action\n";
  out << std::defaultfloat << std::setprecision(4);
  for (std::size_t k = 0; k < result.n_pairs; ++k) {
    const PairReport& r = result.pairs[k];
    out << "  " << std::left << std::setw(20) << volumeName(r.volume_a) << " " << std::setw(20) << volumeName(r.volume_b)
        << std::right << std::setw(9) << r.distance << std::setw(10) << r.force << std::setw(10) << r.damping
        << std::setw(10) << r.reflected_mass_a << std::setw(10) << r.reflected_mass_b << std::setw(11) << r.e_pair
        << std::setw(10) << r.d_ke << std::setw(10) << r.d_os << "  " << toString(r.action) << "\n";
  }
  return 0;
}

std::vector<OptionSpec> cycleOptions() {
  auto o = configurationOptions();
  o.push_back({"qd", "V1,V2,...", "joint velocities in q order (default 0)"});
  o.push_back({"distance-backend", "NAME", "distance backend (default reference)"});
  o.push_back({"dynamics-backend", "NAME", "dynamics backend (default reference)"});
  o.push_back({"implementation", "NAME", "pipeline implementation (default reference)"});
  o.push_back({"coupled", "", "keep J_i M^-1 J_j^T in the reflected mass (deviation from (17))"});
  o.push_back({"json", "", "machine-readable output"});
  return o;
}

const Registrar kCycle{Command{
    "cycle",
    "one control cycle: mode, tau_coll (29), tau_cmd (32), q_d (31) and the n_p closest pairs",
    {"MODEL"},
    cycleOptions(),
    "Runs one cycle of the pipeline from rest (admittance state zero, q_r = q).\n"
    "A reflected mass of 0 marks an immovable contact point (M_d = infinity).\n"
    "The emergency actions follow a reconstruction of the paper's missing eq. (37).\n"
    "JSON: {\"mode\",\"reason\",\"tau_coll\",\"tau_cmd\",\"q_d\",\"pairs\":[{\"volume_a\",\"volume_b\",\"distance\",\n"
    "\"force\",\"damping\",\"reflected_mass_a\",\"reflected_mass_b\",\"d_dot_a\",\"d_dot_b\",\"e_pair\",\"d_ke\",\n"
    "\"d_os\",\"action\"}]}",
    runCycle}};

}  // namespace
}  // namespace sca::cli
