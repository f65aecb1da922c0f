// SPDX-License-Identifier: Apache-2.0
// The only translation unit that includes toml++ (a large header), to keep builds quick.
#include "flyco/platform/param_file.hpp"

#include <fstream>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>

namespace flyco::platform {
namespace {

SourceLocation location_of(const toml::node& node, const std::string& file) {
  const auto& region = node.source();
  return {file, region.begin.line, region.begin.column};
}

// Converts a TOML leaf into a ParamValue; false for arrays, tables, dates and times.
bool to_param_value(const toml::node& node, ParamValue& out) {
  if (auto v = node.as_boolean()) {
    out = v->get();
  } else if (auto i = node.as_integer()) {
    out = static_cast<std::int64_t>(i->get());
  } else if (auto d = node.as_floating_point()) {
    out = d->get();
  } else if (auto s = node.as_string()) {
    out = s->get();
  } else {
    return false;
  }
  return true;
}

std::string_view kind_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "value";
  }
}

}  // namespace

Status parse_param_overrides(const std::string& text, const std::string& file_name,
                             std::vector<ParamOverride>& out) {
  toml::parse_result parsed = toml::parse(std::string_view(text), std::string_view(file_name));
  if (!parsed) {
    const toml::parse_error& err = parsed.error();
    SourceLocation where{file_name, err.source().begin.line, err.source().begin.column};
    return Status::error(where.prefix() + "syntax error: " + std::string(err.description()));
  }
  const toml::table& root = parsed.table();
  std::string errors;
  for (const auto& [module_key, module_node] : root) {
    const std::string module(module_key.str());
    const toml::table* params = module_node.as_table();
    if (params == nullptr) {
      errors += location_of(module_node, file_name).prefix() + module +
                ": parameters must be inside a module table such as [" + module + "]\n";
      continue;
    }
    for (const auto& [key, node] : *params) {
      ParamOverride o;
      o.module = module;
      o.key = std::string(key.str());
      o.where = location_of(node, file_name);
      if (!to_param_value(node, o.value)) {
        errors += o.where.prefix() + "[" + module + "] " + o.key + ": a " +
                  std::string(kind_name(node)) + " is not a parameter value\n";
        continue;
      }
      out.push_back(std::move(o));
    }
  }
  if (!errors.empty()) {
    errors.pop_back();
    return Status::error(errors);
  }
  return Status::ok();
}

Status load_param_file(const std::string& path, const ParamRegistry& registry) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(path + ": cannot open parameter file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::error(path + ": read error");
  std::vector<ParamOverride> overrides;
  if (Status s = parse_param_overrides(text.str(), path, overrides); !s) return s;
  return registry.apply(overrides);
}

}  // namespace flyco::platform
