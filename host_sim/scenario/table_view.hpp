#pragma once
// A TOML table as the loader sees it: how to name it in messages, where it is, and the
// lower-priority tables that supply the keys it omits ([defaults] under an agent).
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "scenario/diagnostics.hpp"

namespace dfcov::sim::scenario_read {

Place place_of(const toml::source_region& region);
Place place_of(const toml::node& node);
Place place_of(const toml::key& key);

// "agents[2]" + "limits" → "agents[2].limits"; the root is "".
std::string join_path(std::string_view parent, std::string_view key);
std::string index_path(std::string_view parent, std::size_t index);

// "a string", "an integer", ...: the type of what the file holds, for "expected X, got Y".
const char* type_phrase(toml::node_type type);

// One table of the file with the path that names it ("defaults.limits").
struct Layer {
  const toml::table* table = nullptr;
  std::string path;
};

class TableView {
 public:
  // A table absent from the file; `place` is that of the table that would hold it.
  TableView(std::string path, Place place) : path_(std::move(path)), place_(place) {}
  // A table of the file. The root is named "" and has no place.
  TableView(const toml::table& table, std::string path);

  // `lower` supplies the keys this view lacks.
  void add_fallback(const TableView& lower);

  const std::string& path() const { return path_; }
  Place place() const { return place_; }
  bool present() const { return !layers_.empty(); }
  const std::vector<Layer>& layers() const { return layers_; }
  // The table the path names, when it is in the file (not only its fallbacks).
  const toml::table* own() const;

  struct Found {
    const toml::node* node = nullptr;  // null when no layer holds the key
    std::string path;                  // the key's path in the layer that holds it
  };
  Found find(std::string_view key) const;

  // Index of the first layer holding any of `keys`, or layers().size(). Keys that are
  // alternatives (sigma_m or sigma_x_m + sigma_y_m) are taken together from one layer.
  std::size_t first_layer_with_any(std::initializer_list<std::string_view> keys) const;
  // The same view restricted to the layers for which `keep(index)` is true.
  template <typename Keep>
  TableView filtered(Keep keep) const {
    TableView out(path_, place_);
    for (std::size_t i = 0; i < layers_.size(); ++i) {
      if (keep(i)) out.layers_.push_back(layers_[i]);
    }
    return out;
  }

  // The sub-table at `key` in every layer; a key that holds something else is reported.
  TableView sub(std::string_view key, Diagnostics& diag) const;

 private:
  std::string path_;
  Place place_;
  std::vector<Layer> layers_;  // highest priority first
};

}  // namespace dfcov::sim::scenario_read
