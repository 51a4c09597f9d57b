// The --finger value of `graspless stability`, parsed strictly.
#include "finger_argument.hpp"

#include <gtest/gtest.h>

#include <string>

namespace graspless::cli {
namespace {

const Body& box() {
  static const Body body{ObjectSpec{}};
  return body;
}

TEST(FingerArgument, ReadsLocationAndOptionalMode) {
  const FingerArgument given = parse_finger_argument("1,-1.5,-3,force", box(), FingerSpec{});
  EXPECT_EQ(given.location, (FingerLocation{1, -1.5, -3.0}));
  EXPECT_EQ(given.mode, ControlMode::kForce);
  const FingerArgument free = parse_finger_argument("4,0.25,1e-1", box(), FingerSpec{});
  EXPECT_EQ(free.location, (FingerLocation{4, 0.25, 0.1}));
  EXPECT_FALSE(free.mode);
}

class MalformedFinger : public ::testing::TestWithParam<std::string> {};

TEST_P(MalformedFinger, IsRefusedQuotingTheValueAndTheFormat) {
  try {
    parse_finger_argument(GetParam(), box(), FingerSpec{});
    FAIL() << "accepted '" << GetParam() << "'";
  } catch (const InputError& error) {
    const std::string message = error.what();
    // Control characters are shown escaped (a NUL would cut the message short).
    const bool printable = GetParam().find('\0') == std::string::npos;
    const std::string shown = printable ? GetParam() : "1,0\\x00,-3";
    EXPECT_NE(message.find("--finger '" + shown + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("FACE,U,V[,MODE]"), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Values, MalformedFinger,
                         ::testing::Values("", ",", "1,0", "1,0,-3,", "1,0,-3,force,", "1,,-3",
                                           " 1,0,-3", "1,0,-3 ", "+1,0,-3", "1,+0,-3", "1.0,0,-3",
                                           "0x1,0,-3", "1,0x1,-3", "1,inf,-3", "1,0,nan",
                                           "1,1e999,-3", "1,0,-1e999", "1,0,-3,Force",
                                           "1,0,-3,hybrid", "99999999999,0,0", "-1,0,0", "6,0,0",
                                           "5,0,0", std::string("1,0\0,-3", 7)));

TEST(FingerArgument, LocationOffTheUsableAreaIsRefused) {
  // Inside the face but within edge_margin of its edge, and low enough that the sphere would cut
  // into the floor.
  for (const std::string text : {"1,2.3,0", "1,0,-4.8"}) {
    try {
      parse_finger_argument(text, box(), FingerSpec{});
      FAIL() << "accepted '" << text << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("not a usable location"), std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace graspless::cli
