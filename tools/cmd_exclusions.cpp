// sca exclusions MODEL [--samples N] [--seed S] [--never] [--margin M] [--out FILE.srdf]:
// SRDF disable_collisions the way MoveIt's Setup Assistant computes its collision matrix.
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "sca/exclusions.hpp"
#include "sca/model_io.hpp"
#include "tools/cli.hpp"

namespace sca::cli {
namespace {

int runExclusions(const ParsedArgs& args, std::ostream& out) {
  const Model model = loadModel(args.positional[0], loadOptions(args));
  ExclusionOptions options;
  options.samples = parseCount(args, "samples", options.samples);
  options.seed = parseCount(args, "seed", options.seed);
  options.include_never = args.has("never");
  if (const auto m = args.value("margin")) {
    const double margin = parseVector(*m, 1, "--margin")[0];
    if (margin < 0.0) throw UsageError("--margin must be >= 0 (got " + *m + ")");
    options.contact_margin = margin;
  }
  ProgressBar bar("sampling");
  options.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
  const ExclusionResult result = computeExclusions(model, options);
  bar.finish();
  const std::string srdf = exclusionsSrdf(model, result);
  const auto file = args.value("out");
  if (!file) {
    out << srdf;
    return 0;
  }
  std::ofstream f(*file);
  f << srdf;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + *file);
  out << "wrote " << *file << ": " << result.disabled.size() << " of " << result.link_pairs
      << " link pairs disabled (Adjacent " << result.count(ExclusionReason::kAdjacent) << ", Default "
      << result.count(ExclusionReason::kDefault) << ", Always " << result.count(ExclusionReason::kAlways) << ", Never "
      << result.count(ExclusionReason::kNever) << "); " << result.samples << " samples, seed " << result.seed
      << ", contact at d <= " << result.contact_margin << " m\n";
  return 0;
}

const Registrar kExclusions{Command{
    "exclusions",
    "SRDF disable_collisions computed as MoveIt's Setup Assistant does (Adjacent, Default, Always, Never)",
    {"MODEL"},
    [] {
      auto o = modelOptions();
      o.insert(o.begin(), {{"samples", "N", "uniform configurations within the joint limits (default 10000)"},
                           {"seed", "S", "seed of the sampler (default 1); the same seed gives the same file"},
                           {"never", "", "also disable pairs in contact in none of the samples (off by default)"},
                           {"margin", "M", "contact when the signed distance <= M [m] (default: the model's d_geom)"},
                           {"out", "FILE", "write the SRDF to FILE and a summary to stdout (default: SRDF to stdout)"}});
      return o;
    }(),
    "Link pairs with volumes on both links are disabled, each for the first reason that holds:\n"
    "  Adjacent  one rigid body (fixed joints) or bodies joined by one joint, also across links\n"
    "            without volumes (the rule loadModel applies when a model has no SRDF)\n"
    "  Default   in contact at the zero configuration\n"
    "  Always    in contact in >= 95 % of the samples (MoveIt's default fraction)\n"
    "  Never     in contact in none of the samples (only with --never: a reactive controller\n"
    "            would rather check a pair too many)\n"
    "Contact: some volume pair of the two links at signed distance <= the margin (reference\n"
    "distance backend). The model's own SRDF exclusions are ignored; its named configurations\n"
    "are copied. Use the result with --srdf FILE, or save it as <model>.srdf beside the URDF.\n"
    "A progress bar is drawn on stderr when it is a terminal and the run takes over a second.",
    runExclusions}};

}  // namespace
}  // namespace sca::cli
