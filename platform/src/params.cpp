// SPDX-License-Identifier: Apache-2.0
#include "flyco/platform/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace flyco::platform {

std::string_view to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
  }
  return "?";
}

std::string format_value(const ParamValue& v) {
  struct Formatter {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", d);
      return buf;
    }
    std::string operator()(const std::string& s) const { return '"' + s + '"'; }
  };
  return std::visit(Formatter{}, v);
}

std::string SourceLocation::prefix() const {
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

void ParamBlock::add_bool(std::string name, bool& field, bool def, std::string description) {
  field = def;
  specs_.push_back({std::move(name), ParamType::kBool, def, false, true, {}, "",
                    std::move(description), &field});
}

void ParamBlock::add_int(std::string name, std::int64_t& field, std::int64_t def,
                         std::int64_t min, std::int64_t max, std::string unit,
                         std::string description) {
  field = def;
  specs_.push_back({std::move(name), ParamType::kInt, def, min, max, {}, std::move(unit),
                    std::move(description), &field});
}

void ParamBlock::add_double(std::string name, double& field, double def, double min, double max,
                            std::string unit, std::string description) {
  field = def;
  specs_.push_back({std::move(name), ParamType::kDouble, def, min, max, {}, std::move(unit),
                    std::move(description), &field});
}

void ParamBlock::add_choice(std::string name, std::string& field, std::string def,
                            std::vector<std::string> choices, std::string description) {
  field = def;
  specs_.push_back({std::move(name), ParamType::kString, std::move(def), std::string{},
                    std::string{}, std::move(choices), "", std::move(description), &field});
}

const ParamSpec* ParamBlock::find(std::string_view name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

void ParamRegistry::add(ParamBlock& block) { blocks_.push_back(&block); }

const ParamBlock* ParamRegistry::find(std::string_view module) const {
  for (const ParamBlock* b : blocks_)
    if (b->module() == module) return b;
  return nullptr;
}

namespace {

// Converts `v` to the spec's type, or says why it cannot. An integer is accepted where a real
// number is expected (TOML writes 2 and 2.0 differently); nothing else is converted.
std::string check_value(const ParamSpec& spec, const ParamValue& v, ParamValue& converted) {
  const std::string expected(to_string(spec.type));
  switch (spec.type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(v)) return "expected bool, got " + format_value(v);
      converted = v;
      return "";
    case ParamType::kInt: {
      if (!std::holds_alternative<std::int64_t>(v)) return "expected int, got " + format_value(v);
      const auto x = std::get<std::int64_t>(v);
      if (x < std::get<std::int64_t>(spec.min) || x > std::get<std::int64_t>(spec.max))
        return "value " + format_value(v) + " outside [" + format_value(spec.min) + ", " +
               format_value(spec.max) + "]" + (spec.unit.empty() ? "" : " " + spec.unit);
      converted = v;
      return "";
    }
    case ParamType::kDouble: {
      double x = 0;
      if (std::holds_alternative<double>(v)) {
        x = std::get<double>(v);
      } else if (std::holds_alternative<std::int64_t>(v)) {
        x = static_cast<double>(std::get<std::int64_t>(v));
      } else {
        return "expected double, got " + format_value(v);
      }
      if (!std::isfinite(x)) return "value " + format_value(x) + " is not finite";
      if (x < std::get<double>(spec.min) || x > std::get<double>(spec.max))
        return "value " + format_value(x) + " outside [" + format_value(spec.min) + ", " +
               format_value(spec.max) + "]" + (spec.unit.empty() ? "" : " " + spec.unit);
      converted = x;
      return "";
    }
    case ParamType::kString: {
      if (!std::holds_alternative<std::string>(v)) return "expected string, got " + format_value(v);
      const auto& s = std::get<std::string>(v);
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        std::string allowed;
        for (const auto& c : spec.choices) allowed += (allowed.empty() ? "" : ", ") + c;
        return "value \"" + s + "\" is not one of: " + allowed;
      }
      converted = v;
      return "";
    }
  }
  return "unknown parameter type";
}

void write(const ParamSpec& spec, const ParamValue& v) {
  std::visit(
      [&](auto* field) {
        using Field = std::remove_pointer_t<decltype(field)>;
        *field = std::get<Field>(v);
      },
      spec.target);
}

}  // namespace

Status ParamRegistry::apply(const std::vector<ParamOverride>& overrides) const {
  std::string errors;
  std::vector<std::pair<const ParamSpec*, ParamValue>> accepted;
  for (const auto& o : overrides) {
    const std::string where = o.where.prefix() + "[" + o.module + "] " + o.key + ": ";
    const ParamBlock* block = find(o.module);
    if (block == nullptr) {
      errors += where + "unknown module '" + o.module + "'\n";
      continue;
    }
    const ParamSpec* spec = block->find(o.key);
    if (spec == nullptr) {
      errors += where + "unknown key '" + o.key + "' in module '" + o.module + "'\n";
      continue;
    }
    ParamValue converted;
    if (std::string why = check_value(*spec, o.value, converted); !why.empty()) {
      errors += where + why + "\n";
      continue;
    }
    accepted.emplace_back(spec, std::move(converted));
  }
  if (!errors.empty()) {
    errors.pop_back();
    return Status::error(errors);
  }
  for (const auto& [spec, value] : accepted) write(*spec, value);
  return Status::ok();
}

std::string ParamRegistry::describe() const {
  std::ostringstream out;
  for (const ParamBlock* b : blocks_) {
    out << "[" << b->module() << "]\n";
    for (const auto& s : b->specs()) {
      const ParamValue current = std::visit([](auto* f) { return ParamValue{*f}; }, s.target);
      out << "  " << s.name << " = " << format_value(current) << "  (" << to_string(s.type)
          << ", default " << format_value(s.default_value);
      if (s.type == ParamType::kInt || s.type == ParamType::kDouble)
        out << ", range [" << format_value(s.min) << ", " << format_value(s.max) << "]";
      if (!s.choices.empty()) {
        out << ", one of";
        for (const auto& c : s.choices) out << " " << c;
      }
      if (!s.unit.empty()) out << ", " << s.unit;
      out << ")\n      " << s.description << "\n";
    }
  }
  return out.str();
}

}  // namespace flyco::platform
