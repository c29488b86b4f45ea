// Checks that a call throws one of the kernel's typed errors and that the
// message says what it is about.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint::test {

template <typename F>
void expect_invalid(F&& f, const std::string& mentions) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInputError (expected one mentioning '" << mentions << "')";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
  }
}

}  // namespace shotpaint::test
