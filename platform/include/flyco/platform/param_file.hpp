// SPDX-License-Identifier: Apache-2.0
#pragma once
// The optional override file, in TOML: one table per module, one key per parameter.
//
//   [health]
//   report_period_s = 2.0
//
// Read with toml++ (Debian libtomlplusplus-dev). A syntax error, a key outside a module table
// or a nested table is reported with file, line and column.
#include <string>
#include <vector>

#include "flyco/platform/params.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::platform {

// Parses `text` (named `file_name` in messages) into overrides.
Status parse_param_overrides(const std::string& text, const std::string& file_name,
                             std::vector<ParamOverride>& out);

// Reads and parses `path`, then applies it to `registry` (all or nothing).
Status load_param_file(const std::string& path, const ParamRegistry& registry);

}  // namespace flyco::platform
