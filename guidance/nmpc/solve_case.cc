#include "guidance/nmpc/solve_case.h"

#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace evacsim::guidance {
namespace {

void Put(std::ostream& out, double x) {
  char text[32];
  std::snprintf(text, sizeof text, " %.17g", x);
  out << text;
}

template <typename Matrix>
void PutAll(std::ostream& out, const Matrix& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) Put(out, m.data()[i]);
}

// By strtod, which reads back the "inf" of an unbounded viewpoint_reach.
void Get(std::istream& in, double& x) {
  std::string token;
  in >> token;
  char* end = nullptr;
  x = std::strtod(token.c_str(), &end);
  if (token.empty() || *end != '\0') in.setstate(std::ios::failbit);
}

template <typename Matrix>
void GetAll(std::istream& in, Matrix& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) Get(in, m.data()[i]);
}

// The input's booleans as one number: bit 1 human_lost, bit 2
// breaking_deadlock (a case recorded before that bit existed reads the same).
constexpr int kHumanLost = 1, kBreakingDeadlock = 2;
int Flags(const NmpcInput& in) {
  return (in.human_lost ? kHumanLost : 0) | (in.breaking_deadlock ? kBreakingDeadlock : 0);
}

}  // namespace

void WriteSolveCase(std::ostream& out, const std::string& label, const NmpcProblem& problem,
                    const Iterate& start) {
  const NmpcInput& in = problem.input();
  out << label << ' ' << problem.switch_step() << ' ' << Flags(in) << ' ' << int(start.has_duals);
  PutAll(out, in.initial);
  PutAll(out, in.human);
  Put(out, in.human_yaw);
  PutAll(out, in.goal);
  for (const Ellipse* e : {&in.current, &in.next}) PutAll(out, e->center), PutAll(out, e->shape);
  Put(out, in.context_sum);
  PutAll(out, in.rejoin_point);
  Put(out, in.viewpoint_reach);
  for (const Eigen::VectorXd* v : {&start.z, &start.lambda, &start.z_lower, &start.z_upper}) {
    PutAll(out, *v);
  }
  out << '\n';
}

std::vector<SolveCase> ReadSolveCases(std::istream& in, const NmpcParams& params) {
  const NmpcProblem sizes(params);
  std::vector<SolveCase> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    SolveCase c;
    int flags = 0, duals = 0;
    fields >> c.label >> c.switch_step >> flags >> duals;
    NmpcInput& x = c.input;
    x.human_lost = (flags & kHumanLost) != 0;
    x.breaking_deadlock = (flags & kBreakingDeadlock) != 0;
    GetAll(fields, x.initial);
    GetAll(fields, x.human);
    Get(fields, x.human_yaw);
    GetAll(fields, x.goal);
    for (Ellipse* e : {&x.current, &x.next}) GetAll(fields, e->center), GetAll(fields, e->shape);
    Get(fields, x.context_sum);
    GetAll(fields, x.rejoin_point);
    Get(fields, x.viewpoint_reach);
    c.start.Resize(sizes);
    c.start.has_duals = duals != 0;
    for (Eigen::VectorXd* v : {&c.start.z, &c.start.lambda, &c.start.z_lower, &c.start.z_upper}) {
      GetAll(fields, *v);
    }
    if (fields.fail()) throw std::runtime_error("malformed solve case: " + line.substr(0, 60));
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace evacsim::guidance
