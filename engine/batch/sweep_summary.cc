#include "engine/batch/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>

#include "engine/batch/paper_table1.h"
#include "engine/batch/paper_table2.h"
#include "engine/common/statistics.h"

namespace evacsim::engine {

namespace {

// The rows of each (scene, messiness, method), in their first order.
struct GroupKey {
  std::string scene;
  Messiness messiness;
  GuidanceMethod method;
  bool operator==(const GroupKey& o) const {
    return scene == o.scene && messiness == o.messiness && method == o.method;
  }
};
using Group = std::pair<GroupKey, std::vector<const TrialRow*>>;

std::vector<Group> Groups(const std::vector<TrialRow>& rows) {
  std::vector<Group> g;
  for (const TrialRow& r : rows) {
    const GroupKey key{r.scene, r.messiness, r.method};
    auto it = std::find_if(g.begin(), g.end(), [&](const Group& e) { return e.first == key; });
    if (it == g.end()) it = g.insert(g.end(), {key, {}});
    it->second.push_back(&r);
  }
  return g;
}

std::string Stem(const std::string& scene) {
  return std::filesystem::path(scene).stem().string();
}

// The scene's name in the tables, with the level where the sweep has
// another level than zero for it.
std::string SceneLabel(const std::vector<TrialRow>& rows, const GroupKey& key) {
  const bool levels = std::any_of(rows.begin(), rows.end(), [&](const TrialRow& r) {
    return r.scene == key.scene && r.messiness != Messiness::kZero;
  });
  return Stem(key.scene) + (levels ? std::string(" (") + ToString(key.messiness) + ")" : "");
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

std::string Cell(double v, int decimals) {
  if (std::isnan(v)) return std::string("-");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return std::string(buf);
}
std::string OursPaper(double ours, double paper, int decimals) {
  return Cell(ours, decimals) + " (" + Cell(paper, decimals) + ")";
}
double MeanOr(const std::vector<double>& v, double scale = 1.0) {
  return v.empty() ? kPaperNone : scale * Mean(v);
}
double MedianOr(const std::vector<double>& v, double scale = 1.0) {
  return v.empty() ? kPaperNone : scale * Median(v);
}

// The paper's Table I layout, one row per group.
void WriteTable1(const std::vector<TrialRow>& rows, std::ostringstream& t) {
  t << "| Scene | Method | Trials | Success | Mean attention % | Median attention % | "
       "Mean TMT s | Median TMT s | Median tmt_ratio | Mean start distance m |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    const PaperTable1Row* p = PaperTable1(key.scene, key.method);
    const auto pv = [&](double PaperTable1Row::*field) { return p ? p->*field : kPaperNone; };
    t << "| " << SceneLabel(rows, key) << " | " << ToString(key.method) << " | " << g.trials
      << " | " << g.reached << "/" << g.trials << " | "
      << OursPaper(MeanOr(g.attention, 100.0), pv(&PaperTable1Row::attention_mean), 1) << " | "
      << OursPaper(MedianOr(g.attention, 100.0), pv(&PaperTable1Row::attention_median), 1) << " | "
      << OursPaper(MeanOr(g.tmt), pv(&PaperTable1Row::tmt_mean), 1) << " | "
      << OursPaper(MedianOr(g.tmt), pv(&PaperTable1Row::tmt_median), 1) << " | "
      << Cell(MedianOr(g.ratio), 2) << " | " << Cell(Mean(g.distance), 1) << " |\n";
  }
  t << "\nOurs, with the paper's Table I in brackets (- where it gives none). TMT and tmt_ratio "
       "are over the trials that reached the exit; tmt_ratio is TMT over the time to walk the "
       "grid geodesic at the person's speed. The paper's starts average 45.5 m from the exit.\n";
}

// The paper's Table II layout for the campus scene: mean TMT per level
// (columns) and method (rows), then the other figures per cell.
void WriteTable2(const std::vector<TrialRow>& rows, const std::string& scene,
                 std::ostringstream& t) {
  const Messiness levels[] = {Messiness::kZero, Messiness::kMedium, Messiness::kHigh};
  const GuidanceMethod methods[] = {GuidanceMethod::kNoContext, GuidanceMethod::kContext};
  const auto stats = [&](GuidanceMethod m, Messiness level) {
    std::vector<const TrialRow*> group;
    for (const TrialRow& r : rows) {
      if (r.scene == scene && r.method == m && r.messiness == level) group.push_back(&r);
    }
    return Stats(group);
  };
  t << "\n### " << Stem(scene) << ": the paper's Table II\n\n"
    << "Mean TMT s, ours (the paper's), over the trials that reached the exit:\n\n"
    << "| | Zero messiness | Medium messiness | High messiness |\n|---|---|---|---|\n";
  for (const GuidanceMethod m : methods) {
    t << "| " << (m == GuidanceMethod::kContext ? "With context" : "Without context");
    for (const Messiness level : levels) {
      t << " | " << OursPaper(MeanOr(stats(m, level).tmt), PaperTable2Tmt(m, level), 1);
    }
    t << " |\n";
  }
  t << "\n| Method | Messiness | Trials | Success | Mean attention % | Mean TMT s | "
       "Mean tmt_ratio |\n|---|---|---|---|---|---|---|\n";
  for (const GuidanceMethod m : methods) {
    for (const Messiness level : levels) {
      const GroupStats g = stats(m, level);
      if (g.trials == 0) continue;
      t << "| " << ToString(m) << " | " << ToString(level) << " | " << g.trials << " | "
        << g.reached << "/" << g.trials << " | " << Cell(MeanOr(g.attention, 100.0), 1) << " | "
        << Cell(MeanOr(g.tmt), 1) << " | " << Cell(MeanOr(g.ratio), 2) << " |\n";
    }
  }
  t << "\nThe paper ran 3 iterations per cell in the Astralis simulator with its own campus "
       "model; ours is the campus mesh of assets/campus with a seeded furniture layout and "
       "start per repeat.\n";
}

}  // namespace

nlohmann::ordered_json SweepSummary(const std::vector<TrialRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [key, group] : Groups(rows)) {
    const GroupStats g = Stats(group);
    nlohmann::ordered_json j;
    j["scene"] = key.scene;
    j["messiness"] = ToString(key.messiness);
    j["method"] = ToString(key.method);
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
  std::ostringstream t;
  WriteTable1(rows, t);
  std::vector<std::string> campus;  // the paper's Table II is of its campus
  for (const TrialRow& r : rows) {
    if (Stem(r.scene) == "campus" &&
        std::find(campus.begin(), campus.end(), r.scene) == campus.end()) {
      campus.push_back(r.scene);
    }
  }
  for (const std::string& scene : campus) WriteTable2(rows, scene, t);
  return t.str();
}

}  // namespace evacsim::engine
