#pragma once
// The agent file's TOML reader (agent_file.cpp and its sections): typed look-ups that report
// every problem as "FILE:LINE:COL: message" instead of stopping at the first. Set-up code.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "dfcov/edge/one_line.hpp"

namespace dfcov::agent::detail {

enum class Bound { any, positive, non_negative };

// A number as an error message writes it (the stream's shortest form).
inline std::string text_of(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// A table row's range as a message writes it: "> 0", "in [0, 0.99]" (rows with min, max and
// min_open; a max at or above `unbounded` is no bound).
template <typename Row>
std::string bounds_of(const Row& row, double unbounded) {
  if (row.max >= unbounded) return std::string(row.min_open ? "> " : ">= ") + text_of(row.min);
  return std::string("in ") + (row.min_open ? "(" : "[") + text_of(row.min) + ", " + text_of(row.max) + "]";
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  void error_at(const toml::source_region& where, const std::string& message) {
    std::ostringstream line;
    line << source_ << ':' << where.begin.line << ':' << where.begin.column << ": " << edge::one_line(message);
    errors_.push_back(line.str());
  }
  void error_in_file(const std::string& message) { errors_.push_back(source_ + ": " + edge::one_line(message)); }
  std::string joined() const {
    std::string all;
    for (const std::string& e : errors_) all += e + '\n';
    return all;
  }
  bool failed() const { return !errors_.empty(); }

  // Unknown keys of a table are errors: a typo must not silently fall back to a default.
  void check_keys(const toml::table& table, const std::string& path, const std::vector<std::string>& allowed) {
    for (const auto& [key, node] : table) {
      bool known = false;
      for (const std::string& a : allowed) known = known || a == key.str();
      if (!known) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        error_at(key.source(), "unknown key '" + qualified(path, std::string(key.str())) + "' (expected one of: " +
                                   list + ")");
      }
    }
  }

  const toml::table* sub(const toml::table& root, const std::string& name) {
    const toml::node* node = root.get(name);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) {
      error_at(node->source(), "'" + name + "' must be a table ([" + name + "])");
      return nullptr;
    }
    return node->as_table();
  }

  // The finite number at `key`, or null when the key is absent or wrong (the latter reported).
  const toml::node* finite_number(const toml::table* table, const std::string& path, const std::string& key,
                                  double& out) {
    if (table == nullptr) return nullptr;
    const toml::node* node = table->get(key);
    if (node == nullptr) return nullptr;
    double v = 0.0;
    if (const auto* f = node->as_floating_point()) {
      v = f->get();
    } else if (const auto* i = node->as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      error_at(node->source(), "'" + qualified(path, key) + "' must be a number");
      return nullptr;
    }
    if (!std::isfinite(v)) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be finite");
      return nullptr;
    }
    out = v;
    return node;
  }

  void number(const toml::table* table, const std::string& path, const std::string& key, Bound bound, double& out) {
    double v = 0.0;
    const toml::node* node = finite_number(table, path, key, v);
    if (node == nullptr) return;
    if (bound == Bound::positive && !(v > 0.0)) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be > 0");
      return;
    }
    if (bound == Bound::non_negative && v < 0.0) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be >= 0");
      return;
    }
    out = v;
  }

  void boolean(const toml::table* table, const std::string& path, const std::string& key, bool& out) {
    if (table == nullptr) return;
    const toml::node* node = table->get(key);
    if (node == nullptr) return;
    const auto* b = node->as_boolean();
    if (b == nullptr) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be true or false");
      return;
    }
    out = b->get();
  }

  bool integer(const toml::table* table, const std::string& path, const std::string& key, std::int64_t lo,
               std::int64_t hi, std::int64_t& out) {
    if (table == nullptr) return false;
    const toml::node* node = table->get(key);
    if (node == nullptr) return false;
    const auto* i = node->as_integer();
    if (i == nullptr) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be an integer");
      return false;
    }
    if (i->get() < lo || i->get() > hi) {
      error_at(node->source(), "'" + qualified(path, key) + "' must be in " + std::to_string(lo) + ".." +
                                   std::to_string(hi) + ", got " + std::to_string(i->get()));
      return false;
    }
    out = i->get();
    return true;
  }

  // Index of the value among `choices`, or -1 when absent or wrong (the latter reported).
  int choice(const toml::table* table, const std::string& path, const std::string& key,
             const std::vector<std::string>& choices) {
    if (table == nullptr) return -1;
    const toml::node* node = table->get(key);
    if (node == nullptr) return -1;
    const auto* s = node->as_string();
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    if (s != nullptr) {
      for (std::size_t i = 0; i < choices.size(); ++i) {
        if (s->get() == choices[i]) return static_cast<int>(i);
      }
    }
    error_at(node->source(), "'" + qualified(path, key) + "' must be one of " + list);
    return -1;
  }

  const toml::node* node_of(const toml::table* table, const std::string& key) {
    return table == nullptr ? nullptr : table->get(key);
  }

  static std::string qualified(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
  std::vector<std::string> errors_;
};

}  // namespace dfcov::agent::detail
