// Reading YAML documents into values, where every problem becomes one line,
// "FILE:LINE: problem", thrown by the caller's error type. The scene reader
// and the map_server reader both read through it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>

namespace evacsim::engine {

// A value and the line it is on: that of its key, since the mark of a missing
// or empty value points past it.
struct Field {
  YAML::Node node;
  int line = 0;
  bool present = false;  // a default YAML::Node is a defined null, so say it
  explicit operator bool() const { return present; }
};

class YamlReader {
 public:
  // `raise` throws the caller's error for a finished message; it must not return.
  using Raise = std::function<void(const std::string& message)>;
  YamlReader(std::string file, Raise raise) : file_(std::move(file)), raise_(std::move(raise)) {}

  // The document's root (its line is 0: a missing top-level key has none).
  // A syntax error fails with the parser's line.
  Field Parse(const std::string& text) const;

  static int Line(const YAML::Node& node);
  [[noreturn]] void Fail(int line, const std::string& problem) const;

  // `f` must be a mapping whose keys are all in `allowed`, each once; an
  // unknown key names a near miss. `where` names it in messages, e.g. "human"
  // ("" for the whole document, called `whole`).
  void CheckMap(const Field& f, const std::string& where,
                std::initializer_list<const char*> allowed,
                const std::string& whole = "the scene") const;

  // The value of `key` in a mapping, with the key's line; absent: !present.
  static Field Get(const Field& map, const char* key);
  Field Required(const Field& map, const char* key, const std::string& where) const;
  // Element i of a sequence, on its own line unless it is empty.
  static Field Element(const Field& seq, std::size_t i);
  // What a value is, for messages: "nothing", "a list of 3", "'abc'".
  static std::string Got(const YAML::Node& node);

  double Number(const Field& f, const std::string& name) const;  // finite
  // A number that satisfies `ok`; `rule` says what that means, e.g. "> 0".
  double Number(const Field& f, const std::string& name, const char* rule,
                const std::function<bool(double)>& ok) const;
  double Positive(const Field& f, const std::string& name) const;
  double NonNegative(const Field& f, const std::string& name) const;
  int Integer(const Field& f, const std::string& name) const;
  std::uint64_t Unsigned(const Field& f, const std::string& name) const;
  std::string String(const Field& f, const std::string& name) const;
  // A list of exactly `size` finite numbers; `form` shows it, e.g. "[x, y]".
  Eigen::VectorXd Vector(const Field& f, const std::string& name, int size, const char* form) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  Raise raise_;
};

}  // namespace evacsim::engine
