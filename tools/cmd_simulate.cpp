// sca simulate MODEL --scenario throw|emergency|campaign [--zeta LIST] [--energy J] [--seed S]
//              [--count N] [--out DIR] ...: the controller in closed loop on Simbody
// (include/sca/simulation.hpp). With --out: per run <scenario>_zeta<z>.csv (per cycle) and
// <scenario>_zeta<z>.traj.csv (q per cycle), and summary.json (the contract with `sca view`,
// README.md "Closed-loop simulation"); without: the summary JSON on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "sca/model_io.hpp"
#include "sca/simulation.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

std::string formatNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

std::vector<double> parseList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v) || v < 0.0) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw UsageError(what + ": '" + item + "' is not a number >= 0");
    }
  }
  if (values.empty()) throw UsageError(what + " is empty");
  return values;
}

double parsePositive(const ParsedArgs& args, const std::string& name, double fallback) {
  const auto v = args.value(name);
  if (!v) return fallback;
  const std::vector<double> x = parseList(*v, "--" + name);
  if (x.size() != 1 || !(x[0] > 0.0)) throw UsageError("--" + name + " needs one number > 0");
  return x[0];
}

std::string volumeName(const Model& model, VolumeIndex v) { return v >= 0 ? model.volumes[v].name : std::string(); }

void pairArray(JsonWriter& j, const Model& model, VolumeIndex a, VolumeIndex b) {
  j.beginArray();
  if (a >= 0) j.value(volumeName(model, a)).value(volumeName(model, b));
  j.endArray();
}

void writeRunCsv(const std::filesystem::path& path, const Model& model, const RunResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << "time,kinetic_energy,field_energy";
  for (const PairTrace& p : r.pairs) {
    const std::string name = volumeName(model, p.volume_a) + "|" + volumeName(model, p.volume_b);
    for (const char* c : {":d", ":d_dot", ":F_rep", ":F_damp", ":E_pair", ":d_ke", ":d_os", ":action"}) f << ',' << name << c;
  }
  f << '\n';
  f.precision(10);
  for (std::size_t k = 0; k < r.cycle_records.size(); ++k) {
    const CycleRecord& c = r.cycle_records[k];
    f << c.time << ',' << c.kinetic_energy << ',' << c.field_energy;
    for (const PairTrace& p : r.pairs)
      f << ',' << p.d[k] << ',' << p.d_dot[k] << ',' << p.F_rep[k] << ',' << p.F_damp[k] << ',' << p.E_pair[k] << ','
        << p.d_ke[k] << ',' << p.d_os[k] << ',' << toString(p.action[k]);
    f << '\n';
  }
}

void writeTrajectoryCsv(const std::filesystem::path& path, const Model& model, const RunResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << "time";
  for (std::int32_t i = 0; i < model.dof(); ++i) f << ',' << model.kinematics.joints[model.kinematics.joint_of_dof[i]].name;
  f << '\n';
  f.precision(10);
  for (std::size_t k = 0; k < r.q.size(); ++k) {
    f << r.cycle_records[k].time;
    for (Eigen::Index i = 0; i < r.q[k].size(); ++i) f << ',' << r.q[k][i];
    f << '\n';
  }
}

void runObject(JsonWriter& j, const Model& model, const RunResult& r, const std::string& csv, const std::string& traj,
               const SimulationOptions& options) {
  j.beginObject();
  j.field("scenario", r.scenario).field("zeta", r.zeta).field("csv", csv).field("trajectory", traj);
  j.field("implementation", r.implementation).field("emergency_logic", r.emergency_logic);
  j.field("initial_kinetic_energy", r.initial_kinetic_energy);
  j.field("min_distance", r.min_distance);
  j.key("min_distance_pair");
  pairArray(j, model, r.min_distance_a, r.min_distance_b);
  j.field("min_distance_time", r.min_distance_time);
  j.field("min_distance_brought_in", r.min_distance_brought_in);
  j.field("collisions", r.collisions.size());
  j.key("collision_events").beginArray();
  for (const CollisionEvent& c : r.collisions) {
    j.beginObject().field("time", c.time).key("pair");
    pairArray(j, model, c.volume_a, c.volume_b);
    j.field("distance", c.distance).endObject();
  }
  j.endArray();
  j.field("brakes_engaged", r.brakes_engaged);
  if (r.brakes_engaged) {
    j.field("brake_time", r.brake_time).field("brake_reason", toString(r.brake_reason)).key("brake_pair");
    pairArray(j, model, r.brake_a, r.brake_b);
    j.field("brake_distance", r.brake_distance).field("brake_d_os", r.brake_d_os);
    j.field("brake_overshoot", r.brake_overshoot).field("brake_margin", r.brake_margin);
    j.field("min_distance_after_brake", r.min_distance_after_brake).field("stop_time", r.stop_time);
  }
  j.field("max_force_applied", r.max_force_applied);
  j.key("crucial_pair");
  pairArray(j, model, r.crucial_a, r.crucial_b);
  j.field("crucial_pair_energy_share", r.crucial_pair_energy_share).field("crucial_pair_time", r.crucial_pair_time);
  j.field("max_energy_share_any_pair", r.max_energy_share_any_pair);
  j.field("E_rep0", r.E_rep0).field("relevant_pairs", r.relevant_pairs);
  j.field("pairs_in_field_at_start", r.pairs_in_field_at_start);
  j.field("total_energy_max_rise", r.total_energy_max_rise).field("total_energy_max_deviation", r.total_energy_max_deviation);
  j.field("energy_balance_error", r.energy_balance_error);
  j.field("max_F_rep_jump", r.max_F_rep_jump).field("max_F_damp_jump", r.max_F_damp_jump);
  j.field("max_F_rep_slope_jump", r.max_F_rep_slope_jump).field("max_F_damp_slope_jump", r.max_F_damp_slope_jump);
  j.field("real_time_factor", r.real_time_factor).field("wall_time", r.wall_time);
  j.field("cpu_real_time_factor", r.cpu_real_time_factor).field("cpu_time", r.cpu_time);
  j.field("duration", r.duration).field("cycles", r.cycles).field("integrator_steps", static_cast<std::int64_t>(r.integrator_steps));
  j.field("integrator_accuracy", options.integrator_accuracy).field("integrator_failed", r.integrator_failed);
  if (r.integrator_failed) j.field("integrator_error", r.integrator_error);
  j.key("pairs").beginArray();
  for (const PairTrace& p : r.pairs) {
    j.beginObject().key("pair");
    pairArray(j, model, p.volume_a, p.volume_b);
    j.field("min_distance", p.min_distance).field("min_distance_time", p.min_distance_time);
    j.field("inside_at_start", p.inside_at_start);
    j.field("max_F_rep_jump", p.max_F_rep_jump).field("max_F_damp_jump", p.max_F_damp_jump);
    j.field("max_F_rep_slope_jump", p.max_F_rep_slope_jump).field("max_F_damp_slope_jump", p.max_F_damp_slope_jump);
    j.endObject();
  }
  j.endArray();
  j.endObject();
}

void summaryHead(JsonWriter& j, const Model& model, const std::string& model_path) {
  j.field("model", model.name).field("model_path", model_path).field("dof", model.dof());
  j.key("joints").beginArray();
  for (std::int32_t i = 0; i < model.dof(); ++i) j.value(model.kinematics.joints[model.kinematics.joint_of_dof[i]].name);
  j.endArray();
  j.key("volumes").beginArray();
  for (const CollisionVolume& v : model.volumes) j.value(v.name);
  j.endArray();
}

/// Writes the files of one recorded run and returns their names.
std::pair<std::string, std::string> writeRunFiles(const std::optional<std::filesystem::path>& dir, const Model& model,
                                                  const RunResult& r) {
  if (!dir) return {"", ""};
  const std::string stem = r.scenario + "_zeta" + formatNumber(r.zeta);
  writeRunCsv(*dir / (stem + ".csv"), model, r);
  writeTrajectoryCsv(*dir / (stem + ".traj.csv"), model, r);
  return {stem + ".csv", stem + ".traj.csv"};
}

void printRunLine(std::ostream& out, const Model& model, const RunResult& r) {
  out << r.scenario << " zeta=" << formatNumber(r.zeta) << " E0=" << formatNumber(r.initial_kinetic_energy)
      << " J  min d=" << formatNumber(r.min_distance) << " m (" << volumeName(model, r.min_distance_a) << "|"
      << volumeName(model, r.min_distance_b) << ")  collisions=" << r.collisions.size()
      << "  brakes=" << (r.brakes_engaged ? "yes" : "no") << "  crucial share=" << formatNumber(r.crucial_pair_energy_share)
      << " (" << volumeName(model, r.crucial_a) << "|" << volumeName(model, r.crucial_b) << " at "
      << formatNumber(r.crucial_pair_time) << " s)  relevant=" << r.relevant_pairs
      << "  RTF=" << formatNumber(r.real_time_factor) << " (CPU " << formatNumber(r.cpu_real_time_factor) << ")\n";
}

int runCampaignCommand(const ParsedArgs& args, std::ostream& out, const Model& model, const SimulationOptions& options,
                       const ThrowSpec& base, const std::optional<std::filesystem::path>& dir) {
  CampaignOptions c;
  c.count = parseCount(args, "count", 100);
  c.seed = parseCount(args, "seed", 1);
  c.base = base;
  if (auto v = args.value("implementation")) c.implementations = {*v};
  ProgressBar bar("campaign");
  const std::vector<CampaignRun> runs =
      runCampaign(model, c, options, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish();

  // Minimum-distance histogram: 5 mm bins from -50 mm to d_start, outer bins open.
  const double bin = 0.005, lo = -0.05, hi = model.params.d_start;
  const auto n_bins = static_cast<std::size_t>(std::lround((hi - lo) / bin));
  struct Group {
    std::string implementation;
    bool emergency;
    std::size_t runs = 0, with_collision = 0, collision_events = 0, brakes = 0, max_force = 0;
    double min_distance = 1e300, worst_margin = 1e300;
    std::vector<std::size_t> histogram;
  };
  std::vector<Group> groups;
  for (const CampaignRun& r : runs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.implementation == r.implementation && g.emergency == r.emergency_logic;
    });
    if (it == groups.end()) {
      groups.push_back(Group{r.implementation, r.emergency_logic, 0, 0, 0, 0, 0, 1e300, 1e300, {}});
      groups.back().histogram.assign(n_bins, 0);
      it = groups.end() - 1;
    }
    ++it->runs;
    if (r.collisions > 0) ++it->with_collision;
    it->collision_events += r.collisions;
    if (r.brakes_engaged) {
      ++it->brakes;
      it->worst_margin = std::min(it->worst_margin, r.brake_margin);
    }
    if (r.max_force_applied) ++it->max_force;
    it->min_distance = std::min(it->min_distance, r.min_distance);
    // Histogram of the closest approach of the pairs the throw brings in (the pairs already in
    // the field at the start keep their constant distances in every run).
    const double x = std::clamp((r.min_distance_brought_in - lo) / bin, 0.0, static_cast<double>(n_bins - 1));
    ++it->histogram[static_cast<std::size_t>(x)];
  }

  // The run closest to contact without (37), re-run with and without it with traces for plots
  // and the viewer.
  std::vector<RunResult> recorded;
  if (!runs.empty()) {
    const auto worst = std::min_element(runs.begin(), runs.end(), [](const CampaignRun& a, const CampaignRun& b) {
      return (a.emergency_logic ? 1e300 : a.min_distance) < (b.emergency_logic ? 1e300 : b.min_distance);
    });
    ThrowSpec spec = base;
    spec.energy = worst->energy;
    Scenario scenario = makeRandomThrowScenario(model, spec, worst->scenario_seed);
    for (const bool emergency : {true, false}) {
      SimulationOptions o = options;
      o.implementation = worst->implementation;
      o.emergency_logic = emergency;
      scenario.name = emergency ? "campaign_worst" : "campaign_worst_no_emergency";
      recorded.push_back(simulate(model, scenario, o));
    }
  }

  std::ostringstream summary;
  JsonWriter j(summary);
  j.beginObject();
  summaryHead(j, model, args.positional[0]);
  j.key("runs").beginArray();
  for (const RunResult& r : recorded) {
    const auto [csv, traj] = writeRunFiles(dir, model, r);
    runObject(j, model, r, csv, traj, options);
  }
  j.endArray();
  j.key("campaign").beginObject();
  j.field("count", c.count).field("seed", static_cast<std::int64_t>(c.seed));
  j.field("energy_min", c.energy_min_factor).field("energy_max", c.energy_max_factor).field("energy_unit", "E_rep(0)");
  j.field("duration", base.duration).field("zeta", base.zeta).field("csv", dir ? "campaign.csv" : "");
  j.field("histogram_of", "min_distance_brought_in");
  j.key("histogram_bin_edges").beginArray();
  for (std::size_t b = 0; b <= n_bins; ++b) j.value(lo + bin * static_cast<double>(b));
  j.endArray();
  j.key("groups").beginArray();
  for (const Group& g : groups) {
    j.beginObject().field("implementation", g.implementation).field("emergency_logic", g.emergency);
    j.field("runs", g.runs).field("runs_with_collision", g.with_collision).field("collision_events", g.collision_events);
    j.field("brake_events", g.brakes).field("max_force_runs", g.max_force).field("min_distance", g.min_distance);
    j.field("worst_brake_margin", g.brakes ? g.worst_margin : 0.0);
    j.key("min_distance_histogram").beginArray();
    for (const std::size_t h : g.histogram) j.value(h);
    j.endArray().endObject();
  }
  j.endArray().endObject();
  j.endObject();

  if (dir) {
    std::ofstream f(*dir / "campaign.csv");
    f << "throw,implementation,emergency_logic,energy,min_distance,min_distance_pair,min_distance_brought_in,collisions,brakes_engaged,"
         "max_force_applied,brake_margin,real_time_factor\n";
    f.precision(10);
    for (const CampaignRun& r : runs)
      f << r.throw_index << ',' << r.implementation << ',' << (r.emergency_logic ? 1 : 0) << ',' << r.energy << ','
        << r.min_distance << ',' << volumeName(model, r.min_distance_a) << '|' << volumeName(model, r.min_distance_b) << ','
        << r.min_distance_brought_in << ',' << r.collisions << ',' << (r.brakes_engaged ? 1 : 0) << ',' << (r.max_force_applied ? 1 : 0) << ','
        << r.brake_margin << ',' << r.real_time_factor << '\n';
    std::ofstream(*dir / "summary.json") << summary.str() << "\n";
    for (const Group& g : groups)
      out << "campaign " << g.implementation << (g.emergency ? " with (37)   " : " without (37)") << ": " << g.runs
          << " runs, " << g.with_collision << " with collision (" << g.collision_events << " events), " << g.brakes
          << " braked, " << g.max_force << " used F_max, min d " << formatNumber(g.min_distance) << " m\n";
  } else {
    out << summary.str() << "\n";
  }
  return 0;
}

int runSimulate(const ParsedArgs& args, std::ostream& out) {
  const Model model = loadModel(args.positional[0]);
  const auto scenario_name = args.value("scenario");
  if (!scenario_name) throw UsageError("--scenario NAME is required (throw, emergency or campaign)");
  const std::string name = *scenario_name;
  if (name != "throw" && name != "emergency" && name != "campaign")
    throw UsageError("unknown scenario '" + name + "' (throw, emergency or campaign)");

  SimulationOptions options;
  if (auto v = args.value("implementation")) options.implementation = *v;
  options.integrator_accuracy = parsePositive(args, "accuracy", options.integrator_accuracy);
  options.brake_torque = parsePositive(args, "brake-torque", options.brake_torque);
  if (args.has("no-emergency")) options.emergency_logic = false;
  if (auto v = args.value("nan-at")) options.inject_nan_at = parseList(*v, "--nan-at").at(0);

  ThrowSpec spec;
  if (auto v = args.value("start")) spec.start_configuration = *v;
  spec.duration = parsePositive(args, "duration", spec.duration);
  // emergency: more kinetic energy than the field holds (E > E_rep(0)).
  spec.energy = parsePositive(args, "energy", name == "emergency" ? kEmergencyEnergy : kThrowEnergy);
  const std::vector<double> zetas =
      parseList(args.value("zeta").value_or(name == "throw" ? "0,0.7,1.0,1.3" : formatNumber(model.params.zeta_2)), "--zeta");

  std::optional<std::filesystem::path> dir;
  if (auto v = args.value("out")) {
    dir = *v;
    std::filesystem::create_directories(*dir);
  }
  if (name == "campaign") {
    spec.zeta = zetas.front();
    return runCampaignCommand(args, out, model, options, spec, dir);
  }

  std::ostringstream summary;
  JsonWriter j(summary);
  j.beginObject();
  summaryHead(j, model, args.positional[0]);
  j.key("runs").beginArray();
  for (const double zeta : zetas) {
    spec.zeta = zeta;
    Scenario scenario = makeThrowScenario(model, spec);
    scenario.name = name;
    const RunResult r = simulate(model, scenario, options);
    const auto [csv, traj] = writeRunFiles(dir, model, r);
    runObject(j, model, r, csv, traj, options);
    if (dir) printRunLine(out, model, r);
  }
  j.endArray().endObject();
  if (dir) {
    std::ofstream(*dir / "summary.json") << summary.str() << "\n";
  } else {
    out << summary.str() << "\n";
  }
  return 0;
}

const Registrar kRegistrar{Command{
    "simulate",
    "the controller in closed loop on a Simbody robot: throw (paper Sec. V), emergency, campaign",
    {"MODEL"},
    {{"scenario", "NAME", "throw | emergency | campaign (required)"},
     {"zeta", "LIST", "damping ratios zeta_1 = zeta_2, e.g. 0,0.7,1.0,1.3 (throw default)"},
     {"energy", "J", "initial kinetic energy of the throw (throw: 0.65, emergency: 12)"},
     {"seed", "S", "campaign seed (default 1)"},
     {"count", "N", "campaign throws (default 100; each with/without (37), per core)"},
     {"out", "DIR", "write CSVs and summary.json to DIR (else the summary on stdout)"},
     {"implementation", "NAME", "pipeline core (default reference; campaign: both)"},
     {"start", "NAME", "start configuration (default arms_in_front)"},
     {"duration", "S", "simulated time per run (default 0.6)"},
     {"accuracy", "A", "integrator accuracy (default 1e-9)"},
     {"brake-torque", "NM", "brake torque per joint, capped at its effort limit (default 200)"},
     {"nan-at", "T", "fault injection: NaN in the measured q at time T"},
     {"no-emergency", "", "switch the emergency logic (37) off"}},
    "Simbody forward dynamics of MODEL with every joint locked except the left arm, the controller\n"
    "at cycle_period with zero-order hold, brakes, and a collision monitor over every checked pair.\n"
    "Output files and summary keys: README.md, section \"Closed-loop simulation\".\n"
    "campaign draws a progress bar on stderr when it is a terminal and the run takes over a second.",
    runSimulate}};

}  // namespace
}  // namespace sca::cli
