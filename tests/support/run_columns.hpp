#pragma once
/// The index of a named column of a run's history (a failed expectation when it is absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "simulation/closed_loop.hpp"

namespace ofc::test {

inline std::size_t column(const simulation::RunResult& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  EXPECT_NE(it, r.columns.end()) << name;
  return static_cast<std::size_t>(it - r.columns.begin());
}

}  // namespace ofc::test
