// JSON text to a document, naming the key being read when the text is malformed.
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "graspless/model/scene.hpp"

namespace graspless {

using nlohmann::json;

namespace {

// Builds the document like json::parse and keeps track of the key being read, so a parse error
// names where it happened: a number beyond a double's range such as 1e999 is refused by the JSON
// reader itself, before the scene's own checks could name its key.
class KeyTrackingParser {
 public:
  KeyTrackingParser(json& document, std::string_view source) : dom_(document), source_(source) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool value_read) { return value() && dom_.boolean(value_read); }
  bool number_integer(json::number_integer_t number) {
    return value() && dom_.number_integer(number);
  }
  bool number_unsigned(json::number_unsigned_t number) {
    return value() && dom_.number_unsigned(number);
  }
  bool number_float(json::number_float_t number, const json::string_t& text) {
    return value() && dom_.number_float(number, text);
  }
  bool string(json::string_t& text) { return value() && dom_.string(text); }
  bool binary(json::binary_t& bytes) { return value() && dom_.binary(bytes); }
  bool start_object(std::size_t elements) {
    value();
    refuse_deep_nesting();
    frames_.push_back({false, 0, {}, {}});
    return dom_.start_object(elements);
  }
  bool key(json::string_t& name) {
    Frame& frame = frames_.back();
    frame.key = name;
    // nlohmann keeps the last of two equal keys; a file that says two things must not have one of
    // them ignored silently.
    if (!frame.keys_seen.insert(name).second) {
      std::ostringstream message;
      message << source_ << ": key '" << path()
              << "' appears twice in one object (expected each key at most once)";
      throw InputError(message.str());
    }
    return dom_.key(name);
  }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t elements) {
    value();
    refuse_deep_nesting();
    frames_.push_back({true, 0, {}, {}});
    return dom_.start_array(elements);
  }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t /*position*/, const std::string& token,
                   const nlohmann::detail::exception& error) {
    const std::string key = path();
    std::ostringstream message;  // not string concatenation: GCC 12 warns falsely (-Wrestrict)
    constexpr int kNumberOverflow = 406;
    if (error.id == kNumberOverflow) {
      message << source_ << ": key '" << key << "': expected a finite number, got " << token
              << " (beyond the range of a double)";
    } else {
      message << source_ << ": not valid JSON, at key '" << (key.empty() ? "(top level)" : key)
              << "' (" << error.what() << ")";
    }
    throw InputError(message.str());
  }

 private:
  struct Frame {
    bool array;
    std::size_t elements_started;
    std::string key;
    std::set<std::string, std::less<>> keys_seen;
  };

  // Graspless files nest a few levels deep. Far deeper documents would later overflow the stack
  // wherever a value is printed or copied recursively (nlohmann's dump() is recursive).
  void refuse_deep_nesting() const {
    constexpr std::size_t kMaxDepth = 64;
    if (frames_.size() < kMaxDepth) return;
    std::ostringstream message;
    message << source_ << ": key '" << path() << "': expected at most " << kMaxDepth
            << " levels of nested arrays and objects";
    throw InputError(message.str());
  }

  // Counts a value inside the innermost array; always true, to chain with the DOM builder.
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().elements_started;
    return true;
  }

  // The key of the value being read, in the notation of JsonNode ("object.size[1]"). The
  // innermost array's element in progress has not been counted yet unless it is a container.
  std::string path() const {
    std::string text;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& frame = frames_[i];
      if (frame.array) {
        const bool innermost = i + 1 == frames_.size();
        const std::size_t index = innermost ? frame.elements_started : frame.elements_started - 1;
        text.append(1, '[').append(std::to_string(index)).append(1, ']');
      } else {
        if (!text.empty()) text.append(1, '.');
        text.append(frame.key);
      }
    }
    return text;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::string source_;
  std::vector<Frame> frames_;
};

}  // namespace

json read_json_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    throw InputError(path.string() + ": cannot open the file (it must exist and be readable)");
  }
  std::ostringstream text;
  text << stream.rdbuf();
  return parse_json_text(text.str(), path.string());
}

json parse_json_text(std::string_view text, std::string_view source) {
  json document;
  KeyTrackingParser parser(document, source);
  json::sax_parse(text, &parser);
  return document;
}

}  // namespace graspless
