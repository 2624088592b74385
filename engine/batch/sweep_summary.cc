#include "engine/batch/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>

#include "engine/batch/paper_table1.h"
#include "engine/common/statistics.h"

namespace evacsim::engine {

namespace {

// The rows of each (scene, method), scenes and methods in their first order.
std::vector<std::pair<std::pair<std::string, GuidanceMethod>, std::vector<const TrialRow*>>> Groups(
    const std::vector<TrialRow>& rows) {
  std::vector<std::pair<std::pair<std::string, GuidanceMethod>, std::vector<const TrialRow*>>> g;
  for (const TrialRow& r : rows) {
    auto it = std::find_if(g.begin(), g.end(), [&](const auto& e) {
      return e.first.first == r.scene && e.first.second == r.method;
    });
    if (it == g.end()) it = g.insert(g.end(), {{r.scene, r.method}, {}});
    it->second.push_back(&r);
  }
  return g;
}

struct GroupStats {
  int trials = 0, reached = 0, stalled = 0, collisions = 0, fallbacks = 0, solver_fallbacks = 0;
  int held_pairs = 0, relaxed = 0, forward_out_of_reach = 0, deadlock_breaks = 0;
  std::vector<double> attention, tmt, ratio, distance;
};

GroupStats Stats(const std::vector<const TrialRow*>& rows) {
  GroupStats g;
  for (const TrialRow* r : rows) {
    ++g.trials;
    g.distance.push_back(r->exit_distance_m);
    g.collisions += r->summary.collisions;
    g.fallbacks += r->summary.fallbacks;
    g.held_pairs += r->summary.held_pairs;
    g.relaxed += r->summary.relaxed;
    g.forward_out_of_reach += r->summary.forward_out_of_reach;
    g.solver_fallbacks += r->summary.solver_fallbacks;
    g.deadlock_breaks += r->summary.deadlock_breaks;
    g.stalled += r->summary.stalled ? 1 : 0;
    if (r->summary.attention_rate) g.attention.push_back(*r->summary.attention_rate);
    if (!r->summary.reached) continue;
    ++g.reached;
    g.tmt.push_back(r->summary.tmt_s);
    if (r->summary.tmt_ratio) g.ratio.push_back(*r->summary.tmt_ratio);
  }
  return g;
}

nlohmann::ordered_json MeanMedian(const std::vector<double>& v) {
  if (v.empty()) return {{"mean", nullptr}, {"median", nullptr}};
  return {{"mean", Mean(v)}, {"median", Median(v)}};
}

}  // namespace

nlohmann::ordered_json SweepSummary(const std::vector<TrialRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    nlohmann::ordered_json j;
    j["scene"] = key.first;
    j["method"] = ToString(key.second);
    // A scene's trials share its guidance.solver (run and trials set it
    // per scene).
    j["solver"] = ToString(group.front()->solver);
    j["trials"] = g.trials;
    j["success_rate"] = double(g.reached) / g.trials;
    j["stalled"] = g.stalled;
    j["attention_rate"] = MeanMedian(g.attention);
    j["tmt_s"] = MeanMedian(g.tmt);
    j["tmt_ratio"] = MeanMedian(g.ratio);
    j["collisions"] = g.collisions;
    j["fallbacks"] = g.fallbacks;
    j["held_pairs"] = g.held_pairs;
    j["relaxed"] = g.relaxed;
    j["forward_out_of_reach"] = g.forward_out_of_reach;
    j["solver_fallbacks"] = g.solver_fallbacks;
    j["deadlock_breaks"] = g.deadlock_breaks;
    j["mean_exit_distance_m"] = Mean(g.distance);
    out.push_back(std::move(j));
  }
  return out;
}

std::string SweepTable(const std::vector<TrialRow>& rows) {
  const auto cell = [](double v, int decimals) {
    if (std::isnan(v)) return std::string("-");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return std::string(buf);
  };
  const auto ours_paper = [&](double ours, double paper, int decimals) {
    return cell(ours, decimals) + " (" + cell(paper, decimals) + ")";
  };
  std::ostringstream t;
  t << "| Scene | Method | Trials | Success | Mean attention % | Median attention % | "
       "Mean TMT s | Median TMT s | Median tmt_ratio | Mean start distance m |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    const PaperTable1Row* p = PaperTable1(key.first, key.second);
    const auto pv = [&](double PaperTable1Row::*field) { return p ? p->*field : kPaperNone; };
    const auto pct = [&](const std::vector<double>& v, bool median) {
      return v.empty() ? kPaperNone : 100.0 * (median ? Median(v) : Mean(v));
    };
    const auto val = [&](const std::vector<double>& v, bool median) {
      return v.empty() ? kPaperNone : (median ? Median(v) : Mean(v));
    };
    t << "| " << std::filesystem::path(key.first).stem().string() << " | " << ToString(key.second)
      << " | " << g.trials << " | " << g.reached << "/" << g.trials << " | "
      << ours_paper(pct(g.attention, false), pv(&PaperTable1Row::attention_mean), 1) << " | "
      << ours_paper(pct(g.attention, true), pv(&PaperTable1Row::attention_median), 1) << " | "
      << ours_paper(val(g.tmt, false), pv(&PaperTable1Row::tmt_mean), 1) << " | "
      << ours_paper(val(g.tmt, true), pv(&PaperTable1Row::tmt_median), 1) << " | "
      << cell(val(g.ratio, true), 2) << " | " << cell(Mean(g.distance), 1) << " |\n";
  }
  t << "\nOurs, with the paper's Table I in brackets (- where it gives none). TMT and tmt_ratio "
       "are over the trials that reached the exit; tmt_ratio is TMT over the time to walk the "
       "grid geodesic at the person's speed. The paper's starts average 45.5 m from the exit.\n";
  return t.str();
}

}  // namespace evacsim::engine
