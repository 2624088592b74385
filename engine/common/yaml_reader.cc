#include "engine/common/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "engine/common/printable.h"

namespace evacsim::engine {

namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// node.as<T>(), or nullopt-like failure as false.
template <typename T>
bool Convert(const YAML::Node& node, T* value) {
  if (!node.IsScalar()) return false;
  try {
    *value = node.as<T>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

Field YamlReader::Parse(const std::string& text) const {
  try {
    return Field{YAML::Load(text), 0, true};
  } catch (const YAML::Exception& e) {
    Fail(e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
}

int YamlReader::Line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlReader::Fail(int line, const std::string& problem) const {
  raise_(file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + problem);
  throw std::logic_error("YamlReader: the error callback returned");
}

void YamlReader::CheckMap(const Field& f, const std::string& where,
                          std::initializer_list<const char*> allowed,
                          const std::string& whole) const {
  const std::string quoted = where.empty() ? whole : "'" + where + "'";
  if (!f.node.IsMap()) Fail(f.line, quoted + " must be a mapping of keys to values");
  std::set<std::string> seen;
  for (const auto& entry : f.node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) Fail(Line(key), "keys in " + quoted + " must be plain names");
    const std::string name = key.Scalar();
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) ==
        allowed.end()) {
      std::string hint;
      size_t best = 3;  // suggest only near misses
      for (const char* a : allowed) {
        const size_t d = EditDistance(name, a);
        if (d < best) best = d, hint = std::string(" (did you mean '") + a + "'?)";
      }
      Fail(Line(key), "unknown key '" + Printable(name) + "' in " + quoted + hint);
    }
    if (!seen.insert(name).second) {
      Fail(Line(key), "duplicate key '" + Printable(name) + "' in " + quoted);
    }
  }
}

Field YamlReader::Get(const Field& map, const char* key) {
  for (const auto& entry : map.node) {
    if (entry.first.Scalar() == key) return Field{entry.second, Line(entry.first), true};
  }
  return Field{};
}

Field YamlReader::Required(const Field& map, const char* key, const std::string& where) const {
  const Field f = Get(map, key);
  if (!f) {
    Fail(map.line, "missing key '" + std::string(key) + "'" +
                       (where.empty() ? std::string() : " in '" + where + "'"));
  }
  return f;
}

Field YamlReader::Element(const Field& seq, size_t i) {
  const YAML::Node node = seq.node[i];
  const int line = Line(node);
  return Field{node, node.IsNull() || line == 0 ? seq.line : line, true};
}

std::string YamlReader::Got(const YAML::Node& node) {
  if (node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a mapping";
  return "'" + Printable(node.Scalar()) + "'";
}

double YamlReader::Number(const Field& f, const std::string& name) const {
  double value = 0.0;
  if (!Convert(f.node, &value)) {
    Fail(f.line, "'" + name + "' must be a number (got " + Got(f.node) + ")");
  }
  if (!std::isfinite(value)) {
    Fail(f.line, "'" + name + "' must be a finite number (got " + Got(f.node) + ")");
  }
  return value;
}

double YamlReader::Number(const Field& f, const std::string& name, const char* rule,
                          const std::function<bool(double)>& ok) const {
  const double value = Number(f, name);
  if (!ok(value)) Fail(f.line, "'" + name + "' must be " + rule + " (got " + Got(f.node) + ")");
  return value;
}

double YamlReader::Positive(const Field& f, const std::string& name) const {
  return Number(f, name, "> 0", [](double v) { return v > 0.0; });
}

double YamlReader::NonNegative(const Field& f, const std::string& name) const {
  return Number(f, name, ">= 0", [](double v) { return v >= 0.0; });
}

int YamlReader::Integer(const Field& f, const std::string& name) const {
  int value = 0;
  if (!Convert(f.node, &value)) {
    Fail(f.line, "'" + name + "' must be an integer (got " + Got(f.node) + ")");
  }
  return value;
}

std::uint64_t YamlReader::Unsigned(const Field& f, const std::string& name) const {
  std::uint64_t value = 0;
  const bool signed_text =
      f.node.IsScalar() && (f.node.Scalar().empty() || f.node.Scalar()[0] == '-');
  if (signed_text || !Convert(f.node, &value)) {
    Fail(f.line, "'" + name + "' must be an integer >= 0 (got " + Got(f.node) + ")");
  }
  return value;
}

std::string YamlReader::String(const Field& f, const std::string& name) const {
  if (!f.node.IsScalar()) Fail(f.line, "'" + name + "' must be a name (got " + Got(f.node) + ")");
  return f.node.Scalar();
}

Eigen::VectorXd YamlReader::Vector(const Field& f, const std::string& name, int size,
                                   const char* form) const {
  if (!f.node.IsSequence() || static_cast<int>(f.node.size()) != size) {
    Fail(f.line, "'" + name + "' must be " + form + ", a list of " + std::to_string(size) +
                     " numbers (got " + Got(f.node) + ")");
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = Number(Element(f, i), name + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace evacsim::engine
