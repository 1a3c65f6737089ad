#pragma once
// Helpers for the protocol tests: literal frames in cansend syntax.
#include <gtest/gtest.h>

#include <string>

#include "adcs/protocol/frame_text.hpp"

namespace adcs::protocol::test {

inline CanFrame frameOf(const std::string& text) {
  auto p = parseFrameText(text);
  EXPECT_TRUE(p.has_value()) << "bad literal " << text;
  return p ? p->frame : CanFrame{};
}

}  // namespace adcs::protocol::test
