#pragma once

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace graspless {

// A read-only view of one value inside a JSON document that knows where it came from, so every
// complaint names the file, the key and what would be accepted. Throws InputError.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string source, std::string key);

  const nlohmann::json& raw() const { return *value_; }
  const std::string& source() const { return source_; }
  const std::string& key() const { return key_; }

  [[noreturn]] void fail(std::string_view expected) const;

  // Objects: the value is an object and holds no key outside `allowed`.
  void require_object(std::initializer_list<std::string_view> allowed) const;
  void require_object(std::span<const std::string_view> allowed) const;
  bool has(std::string_view name) const;
  JsonNode child(std::string_view name) const;  // the key must be present
  std::optional<JsonNode> optional_child(std::string_view name) const;

  // Arrays.
  std::size_t array_size() const;
  void require_array_size(std::size_t size) const;
  JsonNode element(std::size_t index) const;

  // Scalars (all numbers must be finite; 1e999 parses as infinity and is refused).
  double number() const;
  double positive() const;
  double non_negative() const;
  double in_range(double lo, double hi) const;  // closed interval
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  std::uint64_t unsigned_integer() const;
  bool boolean() const;
  std::string string() const;
  std::string one_of(std::initializer_list<std::string_view> choices) const;
  std::string one_of(std::span<const std::string_view> choices) const;
  std::vector<double> numbers(std::size_t count) const;

 private:
  std::string describe_value() const;

  const nlohmann::json* value_;
  std::string source_;
  std::string key_;
};

}  // namespace graspless
