#include "graspless/sim/json_fields.hpp"

#include <cmath>

#include "graspless/model/scene.hpp"

namespace graspless::sim {

JsonFields::JsonFields(const nlohmann::json& json, std::string source, std::string path)
    : json_(&json), source_(std::move(source)), path_(std::move(path)) {
  if (!json_->is_object()) {
    throw InputError(source_ + ": " + (path_.empty() ? std::string("the document") : path_) +
                     " must be a JSON object");
  }
}

std::string JsonFields::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void JsonFields::fail(std::string_view key, std::string_view expected) const {
  throw InputError(source_ + ": key \"" + key_path(key) + "\": expected " + std::string(expected));
}

bool JsonFields::has(std::string_view key) const { return json_->contains(key); }

const nlohmann::json& JsonFields::member(std::string_view key, std::string_view expected) const {
  const auto it = json_->find(key);
  if (it == json_->end()) fail(key, std::string(expected) + " (the key is missing)");
  return *it;
}

double JsonFields::number(std::string_view key) const {
  const nlohmann::json& value = member(key, "a finite number");
  if (!value.is_number() || !std::isfinite(value.get<double>())) fail(key, "a finite number");
  return value.get<double>();
}

std::optional<double> JsonFields::number_or_null(std::string_view key) const {
  const nlohmann::json& value = member(key, "a finite number or null");
  if (value.is_null()) return std::nullopt;
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    fail(key, "a finite number or null");
  }
  return value.get<double>();
}

int JsonFields::integer(std::string_view key) const {
  const nlohmann::json& value = member(key, "an integer");
  if (!value.is_number_integer()) fail(key, "an integer");
  return value.get<int>();
}

bool JsonFields::boolean(std::string_view key) const {
  const nlohmann::json& value = member(key, "true or false");
  if (!value.is_boolean()) fail(key, "true or false");
  return value.get<bool>();
}

std::string JsonFields::string(std::string_view key) const {
  const nlohmann::json& value = member(key, "a string");
  if (!value.is_string()) fail(key, "a string");
  return value.get<std::string>();
}

std::optional<std::string> JsonFields::string_or_null(std::string_view key) const {
  const nlohmann::json& value = member(key, "a string or null");
  if (value.is_null()) return std::nullopt;
  if (!value.is_string()) fail(key, "a string or null");
  return value.get<std::string>();
}

std::vector<double> JsonFields::numbers(std::string_view key, std::size_t size) const {
  const std::string expected = "an array of " + std::to_string(size) + " finite numbers";
  const nlohmann::json& value = member(key, expected);
  if (!value.is_array() || value.size() != size) fail(key, expected);
  std::vector<double> result;
  result.reserve(size);
  for (const nlohmann::json& element : value) {
    if (!element.is_number() || !std::isfinite(element.get<double>())) fail(key, expected);
    result.push_back(element.get<double>());
  }
  return result;
}

JsonFields JsonFields::object(std::string_view key) const {
  const nlohmann::json& value = member(key, "an object");
  if (!value.is_object()) fail(key, "an object");
  return JsonFields(value, source_, key_path(key));
}

std::vector<JsonFields> JsonFields::objects(std::string_view key) const {
  const nlohmann::json& value = member(key, "an array of objects");
  if (!value.is_array()) fail(key, "an array of objects");
  std::vector<JsonFields> result;
  result.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string element_path = key_path(key) + "[" + std::to_string(i) + "]";
    if (!value[i].is_object()) {
      throw InputError(source_ + ": key \"" + element_path + "\": expected an object");
    }
    result.emplace_back(value[i], source_, element_path);
  }
  return result;
}

const nlohmann::json& JsonFields::raw(std::string_view key) const { return member(key, "a value"); }

}  // namespace graspless::sim
