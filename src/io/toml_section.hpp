#pragma once
// A TOML table read with its file and dotted path, so that every error names the file, the
// line and the field; unknown fields are errors. The readers of io/config.cpp build on it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/units.hpp"

namespace graincal {

class Section {
 public:
  Section(const toml::table& table, std::string file, std::string path)
      : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void error_at(const toml::node* node, const std::string& key, const std::string& problem) const {
    // The field's own line where it exists, else the line of its table.
    if (!node) node = table_->get(key);
    const auto line = node ? node->source().begin.line : table_->source().begin.line;
    throw ConfigError(fmt::format("{}:{}: field '{}': {}", file_, line, field(key), problem));
  }

  bool has(const std::string& key) const { return table_->contains(key); }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& [key, node] : *table_) out.emplace_back(key.str());
    return out;
  }

  double number(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const toml::node* node = table_->get(key);
    if (!node) {
      if (fallback) return *fallback;
      error_at(nullptr, key, "missing");
    }
    return number_of(*node, key);
  }

  // The SI unit of a field: set_unit's, else the one its name ends with (io/units.hpp).
  std::optional<std::string> unit_of(const std::string& key) const {
    const auto it = std::find_if(units_.begin(), units_.end(), [&](const auto& u) { return u.first == key; });
    return it != units_.end() ? std::optional<std::string>(it->second) : si_unit_of_field(key);
  }

  // A field whose name does not carry its unit ([[free]] lower, upper and start) takes it here.
  void set_unit(const std::string& key, std::string si_unit) { units_.emplace_back(key, std::move(si_unit)); }

  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (!(v > 0)) error_at(table_->get(key), key, fmt::format("must be > 0, got {}", v));
    return v;
  }

  double in_range(const std::string& key, double lo, double hi, std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (v < lo || v > hi) error_at(table_->get(key), key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
    return v;
  }

  // A whole number in [lo, hi].
  long integer(const std::string& key, long lo, long hi, std::optional<long> fallback = std::nullopt) const {
    const toml::node* node = table_->get(key);
    if (!node && fallback) return *fallback;
    if (node && !node->is_integer()) error_at(node, key, "expected an integer");
    const double v = number(key);
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      error_at(node, key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
    return static_cast<long>(v);
  }

  const toml::node* node_of(const std::string& key) const { return table_->get(key); }

  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) const {
    const toml::node* node = table_->get(key);
    if (!node) {
      if (fallback) return *fallback;
      error_at(nullptr, key, "missing");
    }
    auto value = node->value<std::string>();
    if (!value || !node->is_string()) error_at(node, key, "expected a string");
    return *value;
  }

  bool boolean(const std::string& key, bool fallback) const {
    const toml::node* node = table_->get(key);
    if (!node) return fallback;
    if (!node->is_boolean()) error_at(node, key, "expected true or false");
    return *node->value<bool>();
  }

  std::vector<double> numbers(const std::string& key) const {
    const toml::node* node = table_->get(key);
    if (!node) error_at(nullptr, key, "missing");
    const toml::array* array = node->as_array();
    if (!array || array->empty()) error_at(node, key, "expected a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& item : *array) out.push_back(number_of(item, key));
    return out;
  }

  // A sweep's values: numbers() within [lo, hi], sorted, none listed twice.
  std::vector<double> sweep_values(const std::string& key, double lo, double hi) const {
    std::vector<double> v = numbers(key);
    for (double x : v)
      if (!(x >= lo && x <= hi)) error_at(nullptr, key, fmt::format("{} is outside [{}, {}]", x, lo, hi));
    std::sort(v.begin(), v.end());
    if (std::adjacent_find(v.begin(), v.end()) != v.end()) error_at(nullptr, key, "a value is listed twice");
    return v;
  }

  std::vector<std::string> texts(const std::string& key) const {
    const toml::node* node = table_->get(key);
    if (!node) return {};
    const toml::array* array = node->as_array();
    if (!array) error_at(node, key, "expected an array of strings");
    std::vector<std::string> out;
    for (const auto& item : *array) {
      auto v = item.value<std::string>();
      if (!v) error_at(&item, key, "expected a string in the array");
      out.push_back(*v);
    }
    return out;
  }

  std::optional<Section> sub(const std::string& key) const {
    const toml::node* node = table_->get(key);
    if (!node) return std::nullopt;
    if (!node->is_table()) error_at(node, key, "expected a table");
    return Section(*node->as_table(), file_, field(key));
  }

  Section required_sub(const std::string& key) const {
    auto s = sub(key);
    if (!s) error_at(nullptr, key, "missing section");
    return *s;
  }

  std::vector<Section> array_of_tables(const std::string& key) const {
    std::vector<Section> out;
    const toml::node* node = table_->get(key);
    if (!node) return out;
    const toml::array* array = node->as_array();
    if (!array) error_at(node, key, "expected [[" + field(key) + "]] tables");
    for (std::size_t k = 0; k < array->size(); ++k) {
      const toml::table* t = (*array)[k].as_table();
      if (!t) error_at(&(*array)[k], key, "expected a table");
      out.emplace_back(*t, file_, fmt::format("{}[{}]", field(key), k));
    }
    return out;
  }

  // Unknown keys are errors: a typo must not silently fall back to a default.
  void only(const std::vector<std::string>& allowed) const {
    for (const auto& [key, node] : *table_)
      if (std::find(allowed.begin(), allowed.end(), std::string(key.str())) == allowed.end())
        error_at(&node, std::string(key.str()), "unknown field");
  }

  const std::string& file() const { return file_; }

 private:
  // A TOML number, or a string with a unit ("10 mm/min") where the field has an SI unit.
  double number_of(const toml::node& node, const std::string& key) const {
    if (const auto* text = node.as_string()) {
      const std::optional<std::string> si_unit = unit_of(key);
      if (!si_unit) error_at(&node, key, "expected a number (this field has no unit, so no unit string)");
      const auto value = parse_quantity(text->get(), *si_unit);
      if (!value) error_at(&node, key, value.error());
      return *value;
    }
    std::optional<double> value = node.value<double>();
    if (!value || !(node.is_floating_point() || node.is_integer())) error_at(&node, key, "expected a number");
    if (!std::isfinite(*value)) error_at(&node, key, "must be finite");
    return *value;
  }

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::vector<std::pair<std::string, std::string>> units_;  // set_unit's, by field
};


// Parses a TOML file; a missing file or a syntax error is a ConfigError naming file and line.
toml::table parse_toml_file(const std::filesystem::path& path);

}  // namespace graincal
