#include "graspless/model/json_reader.hpp"

#include <cmath>
#include <sstream>

#include "graspless/model/scene.hpp"

namespace graspless {

JsonNode::JsonNode(const nlohmann::json& value, std::string source, std::string key)
    : value_(&value), source_(std::move(source)), key_(std::move(key)) {}

std::string JsonNode::describe_value() const {
  std::string text = value_->dump();
  constexpr std::size_t kMaxShown = 60;
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return text;
}

void JsonNode::fail(std::string_view expected) const {
  std::ostringstream message;
  message << source_ << ": key '" << (key_.empty() ? std::string("(top level)") : key_)
          << "': expected " << expected << ", got " << describe_value();
  throw InputError(message.str());
}

void JsonNode::require_object(std::initializer_list<std::string_view> allowed) const {
  require_object(std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

void JsonNode::require_object(std::span<const std::string_view> allowed) const {
  if (!value_->is_object()) fail("an object");
  for (const auto& [name, unused] : value_->items()) {
    bool known = false;
    for (std::string_view candidate : allowed) known = known || candidate == name;
    if (known) continue;
    std::string accepted;
    for (std::string_view candidate : allowed) {
      accepted += accepted.empty() ? "" : ", ";
      accepted += candidate;
    }
    const std::string where = key_.empty() ? name : key_ + "." + name;
    throw InputError(source_ + ": unknown key '" + where + "' (accepted keys here: " + accepted +
                     ")");
  }
}

bool JsonNode::has(std::string_view name) const {
  return value_->is_object() && value_->contains(name);
}

JsonNode JsonNode::child(std::string_view name) const {
  if (!value_->is_object()) fail("an object");
  const std::string child_key = key_.empty() ? std::string(name) : key_ + "." + std::string(name);
  const auto found = value_->find(name);
  if (found == value_->end()) {
    throw InputError(source_ + ": key '" + child_key + "' is missing");
  }
  return JsonNode(*found, source_, child_key);
}

std::optional<JsonNode> JsonNode::optional_child(std::string_view name) const {
  if (!has(name)) return std::nullopt;
  return child(name);
}

std::size_t JsonNode::array_size() const {
  if (!value_->is_array()) fail("an array");
  return value_->size();
}

void JsonNode::require_array_size(std::size_t size) const {
  if (!value_->is_array() || value_->size() != size) {
    fail("an array of " + std::to_string(size) + " elements");
  }
}

JsonNode JsonNode::element(std::size_t index) const {
  array_size();
  return JsonNode((*value_)[index], source_, key_ + "[" + std::to_string(index) + "]");
}

double JsonNode::number() const {
  if (!value_->is_number()) fail("a number");
  const double value = value_->get<double>();
  if (!std::isfinite(value)) fail("a finite number");
  return value;
}

double JsonNode::positive() const {
  const double value = number();
  if (!(value > 0.0)) fail("a positive number");
  return value;
}

double JsonNode::non_negative() const {
  const double value = number();
  if (value < 0.0) fail("a number >= 0");
  return value;
}

double JsonNode::in_range(double lo, double hi) const {
  const double value = number();
  if (value < lo || value > hi) {
    std::ostringstream range;
    range << "a number in [" << lo << ", " << hi << "]";
    fail(range.str());
  }
  return value;
}

std::int64_t JsonNode::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!value_->is_number_integer()) fail(expected);
  if (value_->is_number_unsigned() &&
      value_->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
    fail(expected);
  }
  const auto value = value_->get<std::int64_t>();
  if (value < lo || value > hi) fail(expected);
  return value;
}

std::uint64_t JsonNode::unsigned_integer() const {
  if (!value_->is_number_integer()) fail("a non-negative integer");
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  const auto value = value_->get<std::int64_t>();
  if (value < 0) fail("a non-negative integer");
  return static_cast<std::uint64_t>(value);
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail("true or false");
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail("a string");
  return value_->get<std::string>();
}

std::string JsonNode::one_of(std::initializer_list<std::string_view> choices) const {
  return one_of(std::span<const std::string_view>(choices.begin(), choices.size()));
}

std::string JsonNode::one_of(std::span<const std::string_view> choices) const {
  std::string accepted;
  for (std::string_view choice : choices) {
    accepted += accepted.empty() ? "one of " : ", ";
    accepted.append(1, '"').append(choice).append(1, '"');
  }
  if (!value_->is_string()) fail(accepted);
  const auto value = value_->get<std::string>();
  for (std::string_view choice : choices) {
    if (choice == value) return value;
  }
  fail(accepted);
}

std::vector<double> JsonNode::numbers(std::size_t count) const {
  require_array_size(count);
  std::vector<double> values;
  values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) values.push_back(element(i).number());
  return values;
}

}  // namespace graspless
