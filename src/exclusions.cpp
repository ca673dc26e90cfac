// Pairs that must not be checked: the adjacency rule and MoveIt's Setup Assistant procedure
// (Adjacent, Default, Always, Never) on sca's volumes with the reference distance backend.
#include "sca/exclusions.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "sca/distance.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "sca/workload.hpp"

namespace sca {

std::string_view toString(ExclusionReason reason) {
  switch (reason) {
    case ExclusionReason::kAdjacent: return "Adjacent";
    case ExclusionReason::kDefault: return "Default";
    case ExclusionReason::kAlways: return "Always";
    case ExclusionReason::kNever: return "Never";
  }
  return "?";
}

std::vector<std::pair<LinkIndex, LinkIndex>> adjacentLinkPairs(const Model& model, Adjacency rule) {
  const Kinematics& k = model.kinematics;
  const auto n_links = static_cast<LinkIndex>(k.links.size());
  // 1. Nodes. Rigid bodies: a link hanging on its parent by a fixed joint belongs to the parent's
  //    body; parents come before children (Kinematics invariant), so one forward pass suffices.
  std::vector<LinkIndex> body(static_cast<std::size_t>(n_links));
  for (LinkIndex l = 0; l < n_links; ++l) {
    const JointIndex j = k.links[l].parent_joint;
    const bool merge = rule == Adjacency::kRigidBodies && j != kNoIndex && k.joints[j].type == JointType::kFixed;
    body[l] = merge ? body[k.joints[j].parent_link] : l;
  }
  std::vector<bool> link_has_volume(static_cast<std::size_t>(n_links), false), body_has_volume(link_has_volume);
  for (const CollisionVolume& v : model.volumes) {
    link_has_volume[v.link] = true;
    body_has_volume[body[v.link]] = true;
  }
  // 2. Nodes joined by a joint.
  std::vector<std::set<LinkIndex>> neighbours(static_cast<std::size_t>(n_links));
  for (const Joint& j : k.joints) {
    const LinkIndex a = body[j.parent_link], b = body[j.child_link];
    if (a == b) continue;
    neighbours[a].insert(b);
    neighbours[b].insert(a);
  }
  // 3. A node without volumes connects all its neighbours, until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (LinkIndex b = 0; b < n_links; ++b) {
      if (body[b] != b || body_has_volume[b]) continue;
      const std::vector<LinkIndex> around(neighbours[b].begin(), neighbours[b].end());
      for (std::size_t i = 0; i < around.size(); ++i) {
        for (std::size_t m = i + 1; m < around.size(); ++m) {
          changed |= neighbours[around[i]].insert(around[m]).second;
          changed |= neighbours[around[m]].insert(around[i]).second;
        }
      }
    }
  }
  std::vector<std::pair<LinkIndex, LinkIndex>> out;
  for (LinkIndex a = 0; a < n_links; ++a) {
    if (!link_has_volume[a]) continue;
    for (LinkIndex b = a + 1; b < n_links; ++b) {
      if (link_has_volume[b] && (body[a] == body[b] || neighbours[body[a]].count(body[b]))) out.emplace_back(a, b);
    }
  }
  return out;
}

void excludeLinkPair(Model& model, LinkIndex a, LinkIndex b, const std::string& reason) {
  const auto n = static_cast<VolumeIndex>(model.volumes.size());
  for (VolumeIndex i = 0; i < n; ++i) {
    for (VolumeIndex j = 0; j < n; ++j) {
      if (model.volumes[i].link == a && model.volumes[j].link == b && i != j)
        model.excluded_pairs.push_back({std::min(i, j), std::max(i, j), reason});
    }
  }
}

std::size_t ExclusionResult::count(ExclusionReason reason) const {
  return static_cast<std::size_t>(
      std::count_if(disabled.begin(), disabled.end(), [&](const LinkPairExclusion& e) { return e.reason == reason; }));
}

ExclusionResult computeExclusions(const Model& model, const ExclusionOptions& options) {
  if (!(options.always_fraction > 0.0 && options.always_fraction <= 1.0))
    throw std::invalid_argument("computeExclusions: always_fraction must be in (0, 1]");
  ExclusionResult result;
  result.samples = options.samples;
  result.seed = options.seed;
  result.always_fraction = options.always_fraction;
  result.contact_margin = options.contact_margin >= 0.0 ? options.contact_margin : model.params.d_geom;

  // Every volume pair on two different links is a candidate: the model's own exclusions
  // (its SRDF or the adjacency default) are set aside.
  Model all = model;
  all.excluded_pairs.clear();
  finalizeModel(all, "computeExclusions(" + model.name + ")");
  // Link pair of each checked volume pair, numbered densely.
  std::map<std::pair<LinkIndex, LinkIndex>, std::size_t> link_pair_index;
  std::vector<std::pair<LinkIndex, LinkIndex>> link_pairs;
  std::vector<std::size_t> pair_to_link_pair;
  pair_to_link_pair.reserve(all.checked_pairs.size());
  for (const VolumePair& p : all.checked_pairs) {
    const LinkIndex a = all.volumes[p.a].link, b = all.volumes[p.b].link;
    const std::pair<LinkIndex, LinkIndex> key(std::min(a, b), std::max(a, b));
    const auto [it, inserted] = link_pair_index.emplace(key, link_pairs.size());
    if (inserted) link_pairs.push_back(key);
    pair_to_link_pair.push_back(it->second);
  }
  result.link_pairs = link_pairs.size();
  const std::size_t n_link_pairs = link_pairs.size();
  constexpr int kOpen = -1;
  std::vector<int> reason(n_link_pairs, kOpen);
  auto take = [&](std::size_t lp, ExclusionReason r) {
    if (reason[lp] == kOpen) reason[lp] = static_cast<int>(r);
  };

  // Adjacent.
  for (const auto& lp : adjacentLinkPairs(all)) {
    if (const auto it = link_pair_index.find(lp); it != link_pair_index.end()) take(it->second, ExclusionReason::kAdjacent);
  }

  auto backend = makeDistanceBackend("reference", all);
  std::vector<Eigen::Isometry3d> X_WL(all.kinematics.links.size());
  std::vector<PairDistance> d(all.checked_pairs.size());
  std::vector<char> in_contact(n_link_pairs);
  auto contacts = [&](const Eigen::VectorXd& q) {
    computeLinkPoses(all, q, X_WL);
    backend->computeDistances(X_WL, d);
    std::fill(in_contact.begin(), in_contact.end(), 0);
    for (std::size_t i = 0; i < d.size(); ++i)
      if (d[i].distance <= result.contact_margin) in_contact[pair_to_link_pair[i]] = 1;
  };

  // Default: in contact at the zero configuration.
  contacts(Eigen::VectorXd::Zero(all.dof()));
  for (std::size_t lp = 0; lp < n_link_pairs; ++lp)
    if (in_contact[lp]) take(lp, ExclusionReason::kDefault);

  // Always / Never: uniform samples within the joint limits.
  std::vector<std::size_t> contact_count(n_link_pairs, 0);
  std::uint64_t state = options.seed;
  for (std::size_t s = 0; s < options.samples; ++s) {
    contacts(uniformConfiguration(all, state));
    for (std::size_t lp = 0; lp < n_link_pairs; ++lp) contact_count[lp] += static_cast<std::size_t>(in_contact[lp]);
    if (options.progress) options.progress(s + 1, options.samples);
  }
  std::vector<double> fraction(n_link_pairs, 0.0);
  for (std::size_t lp = 0; lp < n_link_pairs && options.samples > 0; ++lp) {
    fraction[lp] = static_cast<double>(contact_count[lp]) / static_cast<double>(options.samples);
    if (fraction[lp] >= options.always_fraction) take(lp, ExclusionReason::kAlways);
    if (options.include_never && contact_count[lp] == 0) take(lp, ExclusionReason::kNever);
  }

  for (std::size_t lp = 0; lp < n_link_pairs; ++lp) {
    const LinkPairExclusion e{link_pairs[lp].first, link_pairs[lp].second,
                              reason[lp] == kOpen ? ExclusionReason::kAdjacent : static_cast<ExclusionReason>(reason[lp]),
                              fraction[lp]};
    (reason[lp] == kOpen ? result.checked : result.disabled).push_back(e);
  }
  const auto by_links = [](const LinkPairExclusion& x, const LinkPairExclusion& y) {
    return std::tie(x.link_a, x.link_b) < std::tie(y.link_a, y.link_b);
  };
  std::sort(result.disabled.begin(), result.disabled.end(), by_links);
  std::sort(result.checked.begin(), result.checked.end(), by_links);
  return result;
}

}  // namespace sca
