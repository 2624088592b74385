#include "engine/batch/results_csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "engine/common/csv_cells.h"

namespace evacsim::engine {

namespace {

// The shortest text that reads back to the same double.
std::string Number(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}
std::string Optional(const std::optional<double>& v) {
  return v ? Number(*v) : std::string();
}

// One cell being read: its text, its column and where it is ("FILE:LINE").
class Cell {
 public:
  Cell(const std::string& text, const char* column, const std::string& where)
      : text_(text), column_(column), where_(where) {}

  const std::string& text() const { return text_; }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw std::runtime_error(where_ + ": " + problem);
  }
  template <typename T>
  bool Parse(T* v) const {
    const auto [end, ec] = std::from_chars(text_.data(), text_.data() + text_.size(), *v);
    return ec == std::errc() && end == text_.data() + text_.size();
  }
  // A finite number: no row of a sweep holds NaN or infinity.
  double Number() const {
    double v = 0.0;
    if (!Parse(&v)) Fail(Column() + "not a number ('" + Shown() + "')");
    if (!std::isfinite(v)) Fail(Column() + "not a finite number ('" + Shown() + "')");
    return v;
  }
  // A trial number, start index or count: 0 to INT_MAX, never truncated.
  int Count() const {
    long long v = 0;
    const auto [end, ec] = std::from_chars(text_.data(), text_.data() + text_.size(), v);
    const bool whole = end == text_.data() + text_.size() && !text_.empty();
    if (!whole || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
      Fail(Column() + "not an integer ('" + Shown() + "')");
    }
    if (ec != std::errc() || v < 0 || v > std::numeric_limits<int>::max()) {
      Fail(Column() + "must be from 0 to " + std::to_string(std::numeric_limits<int>::max()) +
           " (got " + Shown() + ")");
    }
    return int(v);
  }
  bool Flag() const {
    if (text_ != "0" && text_ != "1") Fail(Column() + "must be 0 or 1 (got '" + Shown() + "')");
    return text_ == "1";
  }
  std::optional<double> Optional() const {
    if (text_.empty()) return std::nullopt;
    return Number();
  }

 private:
  std::string Column() const { return "column " + std::string(column_) + ": "; }
  std::string Shown() const { return text_.size() <= 24 ? text_ : text_.substr(0, 24) + "..."; }

  const std::string& text_;
  const char* column_;
  const std::string& where_;
};

// A column of results.csv: its name, how a row's value is written, and how
// it is read back. The table below is the file's only definition.
struct Column {
  const char* name;
  std::string (*write)(const TrialRow&);
  void (*read)(const Cell&, TrialRow*);
};

const Column kColumns[] = {
    {"trial", [](const TrialRow& r) { return std::to_string(r.trial); },
     [](const Cell& c, TrialRow* r) { r->trial = c.Count(); }},
    {"scene", [](const TrialRow& r) { return r.scene; },
     [](const Cell& c, TrialRow* r) { r->scene = c.text(); }},
    {"messiness", [](const TrialRow& r) { return std::string(ToString(r.messiness)); },
     [](const Cell& c, TrialRow* r) {
       if (!ParseMessiness(c.text(), &r->messiness)) {
         c.Fail("unknown messiness '" + c.text() + "'");
       }
     }},
    {"method", [](const TrialRow& r) { return std::string(ToString(r.method)); },
     [](const Cell& c, TrialRow* r) {
       if (!ParseGuidanceMethod(c.text(), &r->method)) c.Fail("unknown method '" + c.text() + "'");
     }},
    {"start", [](const TrialRow& r) { return std::to_string(r.start); },
     [](const Cell& c, TrialRow* r) { r->start = c.Count(); }},
    {"seed", [](const TrialRow& r) { return std::to_string(r.seed); },
     [](const Cell& c, TrialRow* r) {
       if (!c.Parse(&r->seed)) c.Fail("bad seed");
     }},
    {"human_x", [](const TrialRow& r) { return Number(r.pose.human.position.x()); },
     [](const Cell& c, TrialRow* r) { r->pose.human.position.x() = c.Number(); }},
    {"human_y", [](const TrialRow& r) { return Number(r.pose.human.position.y()); },
     [](const Cell& c, TrialRow* r) { r->pose.human.position.y() = c.Number(); }},
    {"human_yaw", [](const TrialRow& r) { return Number(r.pose.human.yaw); },
     [](const Cell& c, TrialRow* r) { r->pose.human.yaw = c.Number(); }},
    {"uav_x", [](const TrialRow& r) { return Number(r.pose.uav.position.x()); },
     [](const Cell& c, TrialRow* r) { r->pose.uav.position.x() = c.Number(); }},
    {"uav_y", [](const TrialRow& r) { return Number(r.pose.uav.position.y()); },
     [](const Cell& c, TrialRow* r) { r->pose.uav.position.y() = c.Number(); }},
    {"uav_yaw", [](const TrialRow& r) { return Number(r.pose.uav.yaw); },
     [](const Cell& c, TrialRow* r) { r->pose.uav.yaw = c.Number(); }},
    {"exit_distance_m", [](const TrialRow& r) { return Number(r.exit_distance_m); },
     [](const Cell& c, TrialRow* r) { r->exit_distance_m = c.Number(); }},
    {"reached", [](const TrialRow& r) { return std::string(r.summary.reached ? "1" : "0"); },
     [](const Cell& c, TrialRow* r) { r->summary.reached = c.Flag(); }},
    {"tmt_s", [](const TrialRow& r) { return Number(r.summary.tmt_s); },
     [](const Cell& c, TrialRow* r) { r->summary.tmt_s = c.Number(); }},
    {"attention_rate", [](const TrialRow& r) { return Optional(r.summary.attention_rate); },
     [](const Cell& c, TrialRow* r) { r->summary.attention_rate = c.Optional(); }},
    {"collisions", [](const TrialRow& r) { return std::to_string(r.summary.collisions); },
     [](const Cell& c, TrialRow* r) { r->summary.collisions = c.Count(); }},
    {"geodesic_m",
     [](const TrialRow& r) {
       return std::isfinite(r.summary.geodesic_m) ? Number(r.summary.geodesic_m) : std::string();
     },
     [](const Cell& c, TrialRow* r) {
       r->summary.geodesic_m = c.Optional().value_or(std::numeric_limits<double>::infinity());
     }},
    {"tmt_ratio", [](const TrialRow& r) { return Optional(r.summary.tmt_ratio); },
     [](const Cell& c, TrialRow* r) { r->summary.tmt_ratio = c.Optional(); }},
    {"mpc_median_ms", [](const TrialRow& r) { return Number(r.summary.mpc_median_ms); },
     [](const Cell& c, TrialRow* r) { r->summary.mpc_median_ms = c.Number(); }},
    {"mpc_p95_ms", [](const TrialRow& r) { return Number(r.summary.mpc_p95_ms); },
     [](const Cell& c, TrialRow* r) { r->summary.mpc_p95_ms = c.Number(); }},
    {"steps", [](const TrialRow& r) { return std::to_string(r.summary.steps); },
     [](const Cell& c, TrialRow* r) { r->summary.steps = c.Count(); }},
    {"solves", [](const TrialRow& r) { return std::to_string(r.summary.solves); },
     [](const Cell& c, TrialRow* r) { r->summary.solves = c.Count(); }},
    {"fallbacks", [](const TrialRow& r) { return std::to_string(r.summary.fallbacks); },
     [](const Cell& c, TrialRow* r) { r->summary.fallbacks = c.Count(); }},
    {"brakes", [](const TrialRow& r) { return std::to_string(r.summary.brakes); },
     [](const Cell& c, TrialRow* r) { r->summary.brakes = c.Count(); }},
    {"regrown", [](const TrialRow& r) { return std::to_string(r.summary.regrown); },
     [](const Cell& c, TrialRow* r) { r->summary.regrown = c.Count(); }},
    {"held_pairs", [](const TrialRow& r) { return std::to_string(r.summary.held_pairs); },
     [](const Cell& c, TrialRow* r) { r->summary.held_pairs = c.Count(); }},
    {"relaxed", [](const TrialRow& r) { return std::to_string(r.summary.relaxed); },
     [](const Cell& c, TrialRow* r) { r->summary.relaxed = c.Count(); }},
    {"forward_out_of_reach",
     [](const TrialRow& r) { return std::to_string(r.summary.forward_out_of_reach); },
     [](const Cell& c, TrialRow* r) { r->summary.forward_out_of_reach = c.Count(); }},
    {"stalled", [](const TrialRow& r) { return std::string(r.summary.stalled ? "1" : "0"); },
     [](const Cell& c, TrialRow* r) { r->summary.stalled = c.Flag(); }},
    {"solver", [](const TrialRow& r) { return std::string(ToString(r.solver)); },
     [](const Cell& c, TrialRow* r) {
       if (!ParseSolverKind(c.text(), &r->solver)) c.Fail("unknown solver '" + c.text() + "'");
     }},
    {"solver_fallbacks",
     [](const TrialRow& r) { return std::to_string(r.summary.solver_fallbacks); },
     [](const Cell& c, TrialRow* r) { r->summary.solver_fallbacks = c.Count(); }},
    {"deadlock_breaks", [](const TrialRow& r) { return std::to_string(r.summary.deadlock_breaks); },
     [](const Cell& c, TrialRow* r) { r->summary.deadlock_breaks = c.Count(); }},
};
constexpr size_t kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

std::string Header() {
  std::string header;
  for (size_t c = 0; c < kColumnCount; ++c) header += std::string(c ? "," : "") + kColumns[c].name;
  return header;
}

}  // namespace

std::string ResultsCsvLine(const TrialRow& r) {
  std::string line;
  for (size_t c = 0; c < kColumnCount; ++c) {
    const std::string field = kColumns[c].write(r);
    if (field.find_first_of(",\"\n") != std::string::npos) {
      throw std::invalid_argument("results.csv: scene name '" + r.scene +
                                  "' has a comma, quote or newline");
    }
    line += (c ? "," : "") + field;
  }
  return line;
}

std::string ResultsCsv(const std::vector<TrialRow>& rows) {
  std::string out = Header() + "\n";
  for (const TrialRow& r : rows) out += ResultsCsvLine(r) + "\n";
  return out;
}

std::vector<TrialRow> ParseResultsCsv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != Header()) {
    throw std::runtime_error(file + ":1: not a results.csv (the header differs)");
  }
  std::vector<TrialRow> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    const std::string where = file + ":" + std::to_string(line_no);
    const std::vector<std::string> f = CsvCells(line);
    if (f.size() != kColumnCount) {
      throw std::runtime_error(where + ": expected " + std::to_string(kColumnCount) +
                               " fields, got " + std::to_string(f.size()));
    }
    TrialRow r;
    for (size_t c = 0; c < kColumnCount; ++c)
      kColumns[c].read(Cell(f[c], kColumns[c].name, where), &r);
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace evacsim::engine
