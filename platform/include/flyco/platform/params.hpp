// SPDX-License-Identifier: Apache-2.0
#pragma once
// Typed parameters (DESIGN.md section 4). Each module declares one ParamBlock that binds its
// parameter names to the fields of its own plain struct, with the compiled-in default, the
// allowed range, the unit and a description. The defaults are written into the struct when a
// parameter is declared, and an override file (param_file.hpp) may change them at boot. After
// boot modules read their struct's fields directly: no string look-up at run time.
//
//   struct HealthParams { double report_period_s; };
//   HealthParams p;
//   ParamBlock block("health");
//   block.add_double("report_period_s", p.report_period_s, 1.0, 0.1, 60.0, "s", "...");
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::platform {

enum class ParamType : std::uint8_t { kBool, kInt, kDouble, kString };
std::string_view to_string(ParamType t);

using ParamValue = std::variant<bool, std::int64_t, double, std::string>;
std::string format_value(const ParamValue& v);

// Where an override came from, for error messages.
struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string prefix() const;  // "file:line:column: "
};

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  ParamValue min;  // numeric types only
  ParamValue max;
  std::vector<std::string> choices;  // string parameters: the allowed values (empty = any)
  std::string unit;
  std::string description;
  std::variant<bool*, std::int64_t*, double*, std::string*> target;
};

class ParamBlock {
 public:
  explicit ParamBlock(std::string module) : module_(std::move(module)) {}

  // Each writes `def` into `field` at once. Declaring is start-up work (it allocates).
  void add_bool(std::string name, bool& field, bool def, std::string description);
  void add_int(std::string name, std::int64_t& field, std::int64_t def, std::int64_t min,
               std::int64_t max, std::string unit, std::string description);
  void add_double(std::string name, double& field, double def, double min, double max,
                  std::string unit, std::string description);
  void add_choice(std::string name, std::string& field, std::string def,
                  std::vector<std::string> choices, std::string description);

  const std::string& module() const { return module_; }
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(std::string_view name) const;

 private:
  std::string module_;
  std::vector<ParamSpec> specs_;
};

// One value from an override file, before it is checked.
struct ParamOverride {
  std::string module;
  std::string key;
  ParamValue value;
  SourceLocation where;
};

class ParamRegistry {
 public:
  // The block must outlive the registry.
  void add(ParamBlock& block);
  const std::vector<ParamBlock*>& blocks() const { return blocks_; }
  const ParamBlock* find(std::string_view module) const;

  // Checks every override (known module and key, right type, in range, allowed choice) and,
  // only if all are valid, writes them into the modules' structs. Otherwise nothing changes and
  // the error lists every bad entry, one per line, each naming file, line and key.
  Status apply(const std::vector<ParamOverride>& overrides) const;

  // Every parameter with its current value, default, range, unit and description.
  std::string describe() const;

 private:
  std::vector<ParamBlock*> blocks_;
};

}  // namespace flyco::platform
