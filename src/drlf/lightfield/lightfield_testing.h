#pragma once
// Test support for the loader tests: quiet loading, the grid a loader found, and messages.

#include <gtest/gtest.h>

#include <string>

#include "drlf/lightfield/lightfield.h"
#include "drlf/lightfield/loaders.h"

namespace drlf::testing {

// Loader options without a progress bar.
inline LoadOptions Quiet() {
  LoadOptions o;
  o.show_progress = false;
  return o;
}

// Fails unless lf is a grid of rows x cols cameras; fatally when it is no grid (call through
// ASSERT_NO_FATAL_FAILURE).
inline void ExpectGrid(const LightField& lf, int rows, int cols) {
  ASSERT_TRUE(lf.grid());
  EXPECT_EQ(lf.grid()->rows, rows);
  EXPECT_EQ(lf.grid()->cols, cols);
}

}  // namespace drlf::testing

// Expects the string haystack to contain needle (and prints haystack when not).
#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)
