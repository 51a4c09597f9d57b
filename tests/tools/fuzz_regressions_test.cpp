// Every input a fuzzer once failed on (fuzz/regressions/<target>/), and the seed corpora, go
// through the same parser as in the fuzz target: each must parse or be refused with an
// InputError, never crash or throw anything else.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "finger_argument.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/plan.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzz = fs::path(GRASPLESS_SOURCE_DIR) / "fuzz";

std::string read_bytes(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* folder : {"regressions", "corpus"}) {
    const fs::path directory = kFuzz / folder / target;
    if (!fs::is_directory(directory)) continue;
    for (const auto& entry : fs::directory_iterator(directory)) {
      if (entry.is_regular_file() && entry.path().filename() != "README.md") {
        files.push_back(entry.path());
      }
    }
  }
  return files;
}

// Runs `parse` on every input of `target`: parsing and InputError are both fine.
template <typename Parse>
void expect_parsed_or_refused(const std::string& target, Parse parse) {
  const std::vector<fs::path> files = inputs_of(target);
  ASSERT_FALSE(files.empty()) << "no seeds for " << target;
  for (const fs::path& file : files) {
    const std::string bytes = read_bytes(file);
    try {
      parse(bytes);
    } catch (const InputError&) {
      // A refusal with a message is the right answer to bad input.
    } catch (const std::exception& error) {
      ADD_FAILURE() << file << ": " << error.what();
    }
  }
}

TEST(FuzzRegressions, SceneParser) {
  expect_parsed_or_refused("scene_parser", [](const std::string& bytes) {
    parse_scene(parse_json_text(bytes, "fuzz.json"), "fuzz.json");
  });
}

TEST(FuzzRegressions, PlanParser) {
  expect_parsed_or_refused("plan_parser", [](const std::string& bytes) {
    parse_plan(parse_json_text(bytes, "fuzz.json"), "fuzz.json");
  });
}

// As in fuzz/finger_argument_fuzzer.cpp: the first byte chooses the box (even) or the prism.
TEST(FuzzRegressions, FingerArgument) {
  ObjectSpec prism;
  prism.shape = ShapeKind::kPrism;
  prism.height = 6.0;
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * kPi * i / 5;
    prism.polygon.emplace_back(4 * std::cos(angle), 4 * std::sin(angle));
  }
  const Body box{ObjectSpec{}};
  const Body pentagon{prism};
  const FingerSpec fingers;
  expect_parsed_or_refused("finger_argument", [&](const std::string& bytes) {
    if (bytes.empty()) return;
    const Body& body = static_cast<unsigned char>(bytes[0]) % 2 == 0 ? box : pentagon;
    cli::parse_finger_argument(std::string_view(bytes).substr(1), body, fingers);
  });
}

}  // namespace
}  // namespace graspless
