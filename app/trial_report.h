// What run and play report of one trial: summary.json's fields, the files of
// the output folder, and the lines printed.
#pragma once

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "engine/common/atomic_file.h"
#include "engine/pictures/canvas.h"
#include "engine/pictures/trial_picture.h"
#include "engine/scene/scene.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/trajectory_log.h"

namespace evacsim::app {

inline std::string Percent(const std::optional<double>& v) {
  if (!v) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * *v);
  return text;
}

// summary.json: the run's settings, then the summary's figures.
inline nlohmann::ordered_json TrialJson(const engine::Scene& scene, const engine::WorldModel& model,
                                        const engine::TrialSummary& summary) {
  nlohmann::ordered_json json;
  json["scene"] = scene.file;
  json["method"] = engine::ToString(scene.guidance.method);
  json["solver"] = engine::ToString(scene.guidance.solver);
  json["seed"] = scene.sim.seed;
  json["human"] = engine::ToString(scene.human.model);
  if (scene.world.kind == engine::WorldKind::kMesh) {
    json["messiness"] = engine::ToString(scene.messiness);
    json["furniture"] = model.furniture.size();
    json["blocked_pathways"] = model.blocked_pathways;
  }
  json.update(engine::ToJson(summary));
  return json;
}

// The trajectory's picture, drawn before any file is written (a caller may
// write more between the two).
inline std::string TrialPng(const engine::TrialSetup& setup, const engine::TrialResult& result) {
  return engine::EncodePng(engine::DrawTrialPicture(setup, result));
}

// trajectory.csv, trajectory.png and summary.json into `out`, each atomically.
inline void WriteTrialFiles(const std::filesystem::path& out, const engine::TrialSetup& setup,
                            const engine::TrialResult& result, const std::string& png,
                            const nlohmann::ordered_json& json) {
  engine::WriteFileAtomically(out / "trajectory.csv",
                              engine::FormatTrajectoryCsv(result.steps, setup.config.dt_s));
  engine::WriteFileAtomically(out / "trajectory.png", png);
  engine::WriteFileAtomically(out / "summary.json", json.dump(2) + "\n");
}

// How the trial ended and what the guide's solves took, one line each.
inline void PrintTrialLines(const engine::Scene& scene, const engine::TrialResult& result,
                            const engine::TrialSummary& summary) {
  std::printf("%s in %.1f s (geodesic %.1f m, tmt_ratio %s), attention %s, %d collisions\n",
              result.reached   ? "reached the exit"
              : result.stalled ? "stalled (the person stood still), did not reach the exit"
              : result.stopped ? "stopped, did not reach the exit"
                               : "did not reach the exit",
              result.tmt_s, summary.geodesic_m,
              summary.tmt_ratio ? std::to_string(*summary.tmt_ratio).c_str() : "n/a",
              Percent(summary.attention_rate).c_str(), result.collisions);
  std::printf(
      "mpc (%s): median %.2f ms, p95 %.2f ms (%d solves, %d fallbacks, %d brakes, %d regrown, "
      "%d held, %d relaxed, %d solver fallbacks, %d deadlock breaks)\n",
      engine::ToString(scene.guidance.solver), summary.mpc_median_ms, summary.mpc_p95_ms,
      summary.solves, summary.fallbacks, summary.brakes, summary.regrown, summary.held_pairs,
      summary.relaxed, summary.solver_fallbacks, summary.deadlock_breaks);
}

}  // namespace evacsim::app
