// Preconditions a caller of the public API can violate hold in every build (not only with
// assertions on) and say what was passed.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/candidates.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

template <typename Call>
std::string invalid_argument_message(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(Preconditions, OneControlOrModePerFinger) {
  const Scene scene;
  const Body body(scene.object);
  mechanics::StabilityEvaluator evaluator(scene, body);
  const std::vector<FingerLocation> fingers{{2, 0, -2}, {3, 0, -2}};
  const std::vector<FingerControl> one_control{{ControlMode::kPosition, 0.0}};
  const std::vector<ControlMode> three_modes(3, ControlMode::kForce);
  const Pose pose{10, 10, 0};
  const Eigen::Vector3d step(0.1, 0, 0);
  const std::string fixed =
      invalid_argument_message([&] { evaluator.evaluate_fixed(pose, step, fingers, one_control); });
  EXPECT_NE(fixed.find("1 given for 2 fingers"), std::string::npos) << fixed;
  const std::string modes =
      invalid_argument_message([&] { evaluator.evaluate_modes(pose, step, fingers, three_modes); });
  EXPECT_NE(modes.find("3 given for 2 fingers"), std::string::npos) << modes;
  EXPECT_FALSE(invalid_argument_message([&] {
                 evaluator.force_range(pose, step, fingers, one_control);
               }).empty());
}

TEST(Preconditions, FacesAndCandidateCounts) {
  const Scene scene;
  const Body body(scene.object);
  const std::string face = invalid_argument_message([&] { body.face(body.face_count()); });
  EXPECT_NE(face.find("face " + std::to_string(body.face_count()) + " does not exist"),
            std::string::npos)
      << face;
  EXPECT_FALSE(invalid_argument_message([&] { body.face(-1); }).empty());
  const std::string candidates =
      invalid_argument_message([&] { CandidateSet(body, scene.fingers, 5); });
  EXPECT_NE(candidates.find("got 5"), std::string::npos) << candidates;
}

}  // namespace
}  // namespace graspless
