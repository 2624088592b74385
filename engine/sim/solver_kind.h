// Which NMPC backend guides a trial: the scene's guidance.solver, and the
// --solver flag of run, trials and bench (evaluation.h builds it).
#pragma once

#include <string>

namespace evacsim::engine {

enum class SolverKind {
  kIpopt,       // guidance::MakeIpoptSolver alone
  kStructured,  // guidance::MakeStructuredSolver, with Ipopt as its fallback
};

// The default of guidance.solver, of --solver and of bench mpc --solver: one
// constant, so that the backend a run uses unasked changes in one place. The
// structured backend passed every test and benchmark target of issue 5.
inline constexpr SolverKind kDefaultSolver = SolverKind::kStructured;

inline const char* ToString(SolverKind kind) {
  switch (kind) {
    case SolverKind::kIpopt: return "ipopt";
    case SolverKind::kStructured: return "structured";
  }
  return "unknown";
}

// Accepts "ipopt" and "structured". Returns false on anything else.
inline bool ParseSolverKind(const std::string& text, SolverKind* kind) {
  if (text == "ipopt") {
    *kind = SolverKind::kIpopt;
  } else if (text == "structured") {
    *kind = SolverKind::kStructured;
  } else {
    return false;
  }
  return true;
}

}  // namespace evacsim::engine
