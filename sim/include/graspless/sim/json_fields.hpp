#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspless::sim {

// Strict reading of one JSON object for the trace and validation readers. Every accessor throws
// InputError with the source (usually the file), the full key path (e.g.
// "samples[3].fingers[1].normal_force") and what would have been accepted.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& json, std::string source, std::string path = {});

  bool has(std::string_view key) const;
  double number(std::string_view key) const;  // finite
  std::optional<double> number_or_null(std::string_view key) const;
  int integer(std::string_view key) const;
  bool boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::optional<std::string> string_or_null(std::string_view key) const;
  // An array of exactly `size` finite numbers.
  std::vector<double> numbers(std::string_view key, std::size_t size) const;
  JsonFields object(std::string_view key) const;
  std::vector<JsonFields> objects(std::string_view key) const;  // array of objects
  const nlohmann::json& raw(std::string_view key) const;

  [[noreturn]] void fail(std::string_view key, std::string_view expected) const;
  std::string key_path(std::string_view key) const;

 private:
  const nlohmann::json& member(std::string_view key, std::string_view expected) const;

  const nlohmann::json* json_;
  std::string source_;
  std::string path_;
};

}  // namespace graspless::sim
