// Equivalence of Pipeline "optimized" with Pipeline "reference" on the Justin-like model: the
// standard workload (sca::standardWorkload) with seeded random q_dot, single cycles and a
// trajectory (admittance state carried over), the coupled variant of (17), and the bad-input
// cases. Same mode, reason, pair set and per-pair actions; numbers within the tolerances below.
// Worst errors are printed at the end (quoted in optimized/README.md). SCA_LONG_TESTS=1: 20,000
// configurations instead of 1,000.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sca/model_io.hpp"
#include "sca/pipeline.hpp"
#include "sca/workload.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

// Tolerances, relative to max(1, |reference value|) per quantity: the optimized pipeline factors
// M = L^T L (tree-sparse) instead of L L^T and sums e^T J_x q_dot over the support path only, so
// inverse masses and everything after them differ by rounding (measured worst ~1e-13, printed).
constexpr double kRelTol = 1e-9;
// Coupled variant of (17): m_rel = 1 / (a + b - 2 c) cancels for two points close together on one
// chain (damping up to ~1e6 N s/m), amplifying rounding by (a + b) / (a + b - 2 c). Measured 6.5e-8.
constexpr double kRelTolCoupledDamping = 1e-6;

const Model& justin() {
  static const Model model = loadModel(test::modelsDir() / "justin");
  return model;
}

bool longRun() {
  const char* v = std::getenv("SCA_LONG_TESTS");
  return v != nullptr && std::string(v) == "1";
}

std::map<std::string, double>& worst() {
  static std::map<std::string, double> all;
  return all;
}
class WorstReporter : public ::testing::Environment {
 public:
  void TearDown() override {
    std::printf("\n%-34s %12s\n", "quantity (optimized vs reference)", "worst rel");
    for (const auto& [name, w] : worst()) std::printf("%-34s %12.3g\n", name.c_str(), w);
  }
};
const auto* const kReporter = ::testing::AddGlobalTestEnvironment(new WorstReporter);

double rel(double ref, double opt) { return std::abs(ref - opt) / std::max(1.0, std::abs(ref)); }

/// Compares two outputs; returns the number of failed checks (reported with `what`).
int compare(const CycleOutput& r, const CycleOutput& o, const std::string& tag, const std::string& what) {
  int failures = 0;
  auto check = [&](const std::string& quantity, double ref, double opt) {
    const double e = rel(ref, opt);
    double& w = worst()[tag + " " + quantity];
    w = std::max(w, e);
    const double tol = (quantity == "damping" && tag.rfind("coupled", 0) == 0) ? kRelTolCoupledDamping : kRelTol;
    if (!(e <= tol) || !std::isfinite(opt)) {
      ++failures;
      ADD_FAILURE() << what << ": " << quantity << " ref " << ref << " opt " << opt;
    }
  };
  EXPECT_EQ(r.n_pairs, o.n_pairs) << what;
  failures += (r.mode != o.mode) + (r.reason != o.reason) + (r.n_pairs != o.n_pairs);
  // Mode and reason must agree unless the approach-sign case below explains it.
  struct ModeCheck {
    const CycleOutput& r;
    const CycleOutput& o;
    const std::string& what;
    bool excused = false;
    ~ModeCheck() {
      if (excused) return;
      EXPECT_EQ(r.mode, o.mode) << what;
      EXPECT_EQ(r.reason, o.reason) << what;
    }
  } mode_check{r, o, what};
  if (r.n_pairs != o.n_pairs) return failures;
  // "Approaching" (33), (37) has a deadband (kApproachSpeedDeadband): a contact speed that is zero
  // up to rounding (|d_dot| ~ 1e-18 m/s, a point on a joint axis) cannot flip the action, so
  // modes, reasons and actions must agree exactly.
  // Pairs are matched by their volumes: two distance backends may order pairs of equal distance
  // (mirror-symmetric arms) differently, and at the n_p boundary may even pick the other one of
  // two tied pairs. An unmatched pair must tie (within 1e-12 m) with an unmatched pair of the
  // other output; the torques are then not comparable and that configuration is counted apart.
  std::array<bool, 256> used{};
  bool set_differs = false;
  for (std::size_t k = 0; k < r.n_pairs; ++k) {
    const PairReport& a = r.pairs[k];
    std::size_t j = 0;
    while (j < o.n_pairs && !(o.pairs[j].volume_a == a.volume_a && o.pairs[j].volume_b == a.volume_b)) ++j;
    const std::string pk = what + " rank " + std::to_string(k);
    if (j == o.n_pairs) {
      set_differs = true;
      continue;
    }
    used[j] = true;
    const PairReport& b = o.pairs[j];
    if (j != k) ++worst()[tag + " (count) reordered tied pairs"];
    EXPECT_EQ(a.action, b.action) << pk << " " << toString(a.action) << "/" << toString(b.action) << " d "
                                  << a.distance << "/" << b.distance << " d_os " << a.d_os << "/" << b.d_os << " d_ke "
                                  << a.d_ke << "/" << b.d_ke << " d_dot " << a.d_dot_a << "/" << b.d_dot_a << " "
                                  << a.d_dot_b << "/" << b.d_dot_b;
    failures += (a.action != b.action);
    check("distance", a.distance, b.distance);
    check("force", a.force, b.force);
    check("damping", a.damping, b.damping);
    check("reflected_mass", a.reflected_mass_a, b.reflected_mass_a);
    check("reflected_mass", a.reflected_mass_b, b.reflected_mass_b);
    check("d_dot", a.d_dot_a, b.d_dot_a);
    check("d_dot", a.d_dot_b, b.d_dot_b);
    check("e_pair", a.e_pair, b.e_pair);
    check("d_ke", a.d_ke, b.d_ke);
    check("d_os", a.d_os, b.d_os);
  }
  if (set_differs) {
    ++worst()[tag + " (count) n_p boundary ties"];
    for (std::size_t k = 0; k < r.n_pairs; ++k) {
      std::size_t j = 0;
      while (j < o.n_pairs && !(o.pairs[j].volume_a == r.pairs[k].volume_a && o.pairs[j].volume_b == r.pairs[k].volume_b)) ++j;
      if (j < o.n_pairs) continue;
      bool tied = false;
      for (std::size_t m = 0; m < o.n_pairs; ++m)
        tied |= !used[m] && std::abs(o.pairs[m].distance - r.pairs[k].distance) <= 1e-12;
      EXPECT_TRUE(tied) << what << ": pair (" << r.pairs[k].volume_a << ", " << r.pairs[k].volume_b
                        << ") missing from the optimized output without a tie";
      failures += !tied;
    }
    return failures;
  }
  for (Eigen::Index i = 0; i < r.tau_coll.size(); ++i) {
    check("tau_coll", r.tau_coll[i], o.tau_coll[i]);
    check("tau_cmd", r.tau_cmd[i], o.tau_cmd[i]);
  }
  for (Eigen::Index i = 0; i < r.q_d.size(); ++i) check("q_d", r.q_d[i], o.q_d[i]);
  return failures;
}

struct Case {
  std::string tag;
  std::string distance_backend;
  bool coupled = false;
  double speed_sigma = 0.3;  ///< [rad/s]
};

class PipelineEquivalence : public ::testing::TestWithParam<Case> {};

TEST_P(PipelineEquivalence, SameOutputsOnTheStandardWorkload) {
  const Case& c = GetParam();
  Model model = justin();
  model.params.coupled_reflected_mass = c.coupled;
  PipelineOptions ref_options;  // reference pipeline, reference backends
  PipelineOptions opt_options;
  opt_options.implementation = "optimized";
  opt_options.distance_backend = c.distance_backend;
  const auto reference = makePipeline(model, ref_options);
  const auto optimized = makePipeline(model, opt_options);
  CycleOutput out_r = reference->makeOutput(), out_o = optimized->makeOutput();

  const std::size_t count = longRun() ? 20'000 : 1'000;
  const std::vector<Eigen::VectorXd> qs = standardWorkload(model, {count, 0.5, 2011});
  std::mt19937 rng(250);
  std::normal_distribution<double> speed(0.0, c.speed_sigma);
  std::map<CycleMode, int> modes;
  int failures = 0;
  for (std::size_t k = 0; k < qs.size() && failures < 20; ++k) {
    CycleInput in;
    in.q = qs[k];
    in.qd = Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); });
    reference->reset();
    optimized->reset();
    reference->step(in, out_r);
    optimized->step(in, out_o);
    ++modes[out_r.mode];
    failures += compare(out_r, out_o, c.tag, c.tag + " config " + std::to_string(k));
  }
  std::printf("%s: %zu configurations, modes normal %d max_force %d brakes %d\n", c.tag.c_str(), qs.size(),
              modes[CycleMode::kNormal], modes[CycleMode::kMaxForce], modes[CycleMode::kBrakesEngaged]);
}

// A trajectory without reset: the admittance state (31) and the brake latch carry over.
TEST_P(PipelineEquivalence, SameOutputsAlongATrajectory) {
  const Case& c = GetParam();
  Model model = justin();
  model.params.coupled_reflected_mass = c.coupled;
  PipelineOptions opt_options;
  opt_options.implementation = "optimized";
  opt_options.distance_backend = c.distance_backend;
  const auto reference = makePipeline(model);
  const auto optimized = makePipeline(model, opt_options);
  CycleOutput out_r = reference->makeOutput(), out_o = optimized->makeOutput();
  const std::vector<Eigen::VectorXd> qs = standardWorkload(model, {400, 1.0, 7});  // along the motion
  std::mt19937 rng(3);
  std::normal_distribution<double> speed(0.0, 0.05);
  int failures = 0;
  for (std::size_t k = 0; k < qs.size() && failures < 20; ++k) {
    CycleInput in;
    in.q = qs[k];
    in.qd = Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); });
    if (k % 3 == 0) in.q_r = Eigen::VectorXd::Constant(model.dofPosition(), 0.01 * static_cast<double>(k % 7));
    reference->step(in, out_r);
    optimized->step(in, out_o);
    failures += compare(out_r, out_o, c.tag + " trajectory", c.tag + " trajectory step " + std::to_string(k));
    if (out_r.mode == CycleMode::kBrakesEngaged && k % 50 == 0) {
      reference->reset();
      optimized->reset();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Justin, PipelineEquivalence,
    ::testing::Values(Case{"optimized-distance", "optimized"}, Case{"reference-distance", "reference"},
                      Case{"coupled", "optimized", true}, Case{"fast", "optimized", false, 1.5}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string s = info.param.tag;
      std::replace(s.begin(), s.end(), '-', '_');
      return s;
    });

// Bad inputs give the same mode and reason in both, and both latch until reset.
TEST(PipelineEquivalenceBadInput, SameModeAndReason) {
  const Model& model = justin();
  PipelineOptions opt_options;
  opt_options.implementation = "optimized";
  opt_options.distance_backend = "optimized";
  const auto reference = makePipeline(model);
  const auto optimized = makePipeline(model, opt_options);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CycleInput good;
  good.q = model.findConfiguration("home") ? model.findConfiguration("home")->q : Eigen::VectorXd::Zero(model.dof());
  good.qd = Eigen::VectorXd::Constant(model.dof(), 0.01);
  std::vector<std::pair<std::string, CycleInput>> bad;
  auto add = [&](const std::string& name, auto edit) {
    CycleInput in = good;
    edit(in);
    bad.emplace_back(name, in);
  };
  add("nan q", [&](CycleInput& in) { in.q[3] = nan; });
  add("inf qd", [&](CycleInput& in) { in.qd[0] = inf; });
  add("nan q_r", [&](CycleInput& in) { in.q_r = Eigen::VectorXd::Constant(model.dofPosition(), nan); });
  add("short q", [&](CycleInput& in) { in.q.conservativeResize(model.dof() - 1); });
  add("long qd", [&](CycleInput& in) { in.qd.conservativeResize(model.dof() + 2); });
  add("empty qd", [&](CycleInput& in) { in.qd.resize(0); });
  add("wrong q_r", [&](CycleInput& in) { in.q_r = Eigen::VectorXd::Zero(model.dofPosition() + 1); });
  for (const auto& [name, in] : bad) {
    CycleOutput out_r = reference->makeOutput(), out_o = optimized->makeOutput();
    reference->reset();
    optimized->reset();
    reference->step(good, out_r);
    optimized->step(good, out_o);
    compare(out_r, out_o, "bad-input", name + " (good step before)");
    const CycleMode m_r = reference->step(in, out_r);
    const CycleMode m_o = optimized->step(in, out_o);
    EXPECT_EQ(m_r, CycleMode::kBrakesEngaged) << name;
    EXPECT_EQ(m_o, m_r) << name;
    EXPECT_EQ(out_o.reason, out_r.reason) << name << ": " << toString(out_r.reason) << "/" << toString(out_o.reason);
    EXPECT_TRUE(out_o.tau_cmd.allFinite() && out_o.tau_coll.allFinite() && out_o.q_d.allFinite()) << name;
    compare(out_r, out_o, "bad-input", name);
    // Latched: the next good step still brakes, with reason kLatched, until reset().
    reference->step(good, out_r);
    optimized->step(good, out_o);
    EXPECT_EQ(out_o.mode, CycleMode::kBrakesEngaged) << name;
    EXPECT_EQ(out_o.reason, StopReason::kLatched) << name;
    compare(out_r, out_o, "bad-input", name + " (latched)");
  }
  // Output buffers of the wrong size: both report a size mismatch and write nothing else.
  CycleOutput small_r, small_o;
  EXPECT_EQ(reference->step(good, small_r), optimized->step(good, small_o));
  EXPECT_EQ(small_r.reason, small_o.reason);
}

// step() allocates nothing after construction, on workload inputs (normal, max force, brakes)
// and on bad inputs.
TEST(PipelineEquivalenceAllocation, OptimizedStepDoesNotAllocate) {
  const Model& model = justin();
  PipelineOptions options;
  options.implementation = "optimized";
  options.distance_backend = "optimized";
  const auto pipeline = makePipeline(model, options);
  CycleOutput out = pipeline->makeOutput();
  std::vector<CycleInput> inputs;
  std::mt19937 rng(11);
  std::normal_distribution<double> speed(0.0, 1.0);
  for (const Eigen::VectorXd& q : standardWorkload(model, {64, 0.5, 2011})) {
    CycleInput in;
    in.q = q;
    in.qd = Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); });
    inputs.push_back(in);
  }
  CycleInput nan_in = inputs[0];
  nan_in.q[0] = std::numeric_limits<double>::quiet_NaN();
  inputs.push_back(nan_in);
  CycleInput short_in = inputs[0];
  short_in.qd.resize(3);
  inputs.push_back(short_in);
  pipeline->step(inputs[0], out);
  std::array<int, 3> modes{};  // by CycleMode; a std::map would allocate inside the counter
  test::AllocationCounter counter;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const std::int64_t before = counter.count();
    ++modes[static_cast<std::size_t>(pipeline->step(inputs[k], out))];
    pipeline->reset();
    EXPECT_EQ(counter.count(), before) << "input " << k << " mode " << toString(out.mode) << " " << toString(out.reason);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(modes[static_cast<std::size_t>(CycleMode::kBrakesEngaged)], 0);
}

// Every bundled robot (models/models.txt): the optimized pipeline against the reference, both on
// the reference distance backend, 200 workload configurations each, same checks and tolerances.
// The distance backends are compared apart (equivalence_distance_test): where the closest points
// are not unique (Baxter's parallel gripper fingers) two correct backends return different
// contact points, and with them different d_dot and reflected masses (measured at workload
// configuration 6: finger-tip witness points 9 mm apart at equal distance, d_dot 7e-3 relative).
class BundledModelPipeline : public ::testing::TestWithParam<std::string> {};
TEST_P(BundledModelPipeline, SameOutputsOnTheStandardWorkload) {
  const Model model = loadModel(test::modelsDir() / GetParam());
  PipelineOptions opt_options;
  opt_options.implementation = "optimized";
  opt_options.distance_backend = "reference";
  const auto reference = makePipeline(model);
  const auto optimized = makePipeline(model, opt_options);
  CycleOutput out_r = reference->makeOutput(), out_o = optimized->makeOutput();
  std::mt19937 rng(250);
  std::normal_distribution<double> speed(0.0, 0.3);
  int failures = 0;
  const std::vector<Eigen::VectorXd> qs = standardWorkload(model, {200, 0.5, 2011});
  for (std::size_t k = 0; k < qs.size() && failures < 20; ++k) {
    const CycleInput in{qs[k], Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); }), {}};
    reference->reset();
    optimized->reset();
    reference->step(in, out_r);
    optimized->step(in, out_o);
    failures += compare(out_r, out_o, GetParam(), GetParam() + " config " + std::to_string(k));
  }
}
INSTANTIATE_TEST_SUITE_P(Models, BundledModelPipeline, ::testing::ValuesIn(test::bundledModels()));

}  // namespace
}  // namespace sca
