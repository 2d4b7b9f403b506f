#include "scenario/table_view.hpp"

namespace dfcov::sim::scenario_read {

Place place_of(const toml::source_region& region) {
  return Place{static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}
Place place_of(const toml::node& node) { return place_of(node.source()); }
Place place_of(const toml::key& key) { return place_of(key.source()); }

std::string join_path(std::string_view parent, std::string_view key) {
  std::string out(parent);
  if (!out.empty()) out += '.';
  out += key;
  return out;
}

std::string index_path(std::string_view parent, std::size_t index) {
  return std::string(parent) + '[' + std::to_string(index) + ']';
}

const char* type_phrase(toml::node_type type) {
  switch (type) {
    case toml::node_type::none: return "nothing";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
  }
  return "an unknown value";
}

TableView::TableView(const toml::table& table, std::string path)
    : path_(std::move(path)), place_(path_.empty() ? Place{} : place_of(table)) {
  layers_.push_back(Layer{&table, path_});
}

void TableView::add_fallback(const TableView& lower) {
  layers_.insert(layers_.end(), lower.layers_.begin(), lower.layers_.end());
}

const toml::table* TableView::own() const {
  return !layers_.empty() && layers_.front().path == path_ ? layers_.front().table : nullptr;
}

TableView::Found TableView::find(std::string_view key) const {
  for (const Layer& layer : layers_) {
    if (const toml::node* node = layer.table->get(key)) return Found{node, join_path(layer.path, key)};
  }
  return Found{nullptr, join_path(path_, key)};
}

std::size_t TableView::first_layer_with_any(std::initializer_list<std::string_view> keys) const {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    for (std::string_view key : keys) {
      if (layers_[i].table->contains(key)) return i;
    }
  }
  return layers_.size();
}

TableView TableView::sub(std::string_view key, Diagnostics& diag) const {
  TableView out(join_path(path_, key), place_);
  for (const Layer& layer : layers_) {
    const toml::node* node = layer.table->get(key);
    if (node == nullptr) continue;
    const std::string path = join_path(layer.path, key);
    if (const toml::table* table = node->as_table()) {
      if (out.layers_.empty() && path == out.path_) out.place_ = place_of(*table);
      out.layers_.push_back(Layer{table, path});
    } else {
      diag.error(place_of(*node),
                 path + ": expected a table, got " + type_phrase(node->type()));
    }
  }
  return out;
}

}  // namespace dfcov::sim::scenario_read
