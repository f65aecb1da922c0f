// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reads a TSPLIB ATSP file (EDGE_WEIGHT_TYPE EXPLICIT, EDGE_WEIGHT_FORMAT FULL_MATRIX) into an
// AtspProblem. Other formats are refused with the reason.
#include <fstream>
#include <sstream>
#include <string>

#include "flyco/planning/atsp.hpp"

namespace flyco::bench {

inline bool read_tsplib_atsp(const std::string& path, planning::AtspProblem& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t\r") + 1);
    std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (key == "DIMENSION") n = std::stoul(value);
    if (key == "EDGE_WEIGHT_FORMAT" && value != "FULL_MATRIX") {
      error = path + ": EDGE_WEIGHT_FORMAT " + value + " is not supported";
      return false;
    }
    if (key == "EDGE_WEIGHT_SECTION") break;
  }
  if (n == 0) {
    error = path + ": no DIMENSION";
    return false;
  }
  out.n = n;
  out.start = -1;
  out.cost.resize(n * n);
  for (std::size_t i = 0; i < n * n; ++i)
    if (!(in >> out.cost[i])) {
      error = path + ": matrix ends after " + std::to_string(i) + " of " + std::to_string(n * n) + " values";
      return false;
    }
  return true;
}

}  // namespace flyco::bench
