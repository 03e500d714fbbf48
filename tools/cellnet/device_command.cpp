// SPDX-License-Identifier: Apache-2.0
// `cellnet device --cell NAME --name DEV [--plugin LIB]`: host one device plugin in its own process.
// `cellnet device --plugin LIB --describe [--json]`: the parameters a plugin declares, without a cell.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cellnet/plugin_host/plugin_library.hpp"
#include "cellnet/runtime/device_main.hpp"
#include "cellnet/runtime/run.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "plugin_dirs.hpp"
#include "run_outcome.hpp"

namespace cellnet::cli {
namespace {

extern "C" void on_device_stop(int) {
  runtime::request_device_stop();
}

/// The plugin a user names: a path as given, or a name looked up beside this program's build or install.
plugin::ResolveResult find_plugin(const std::string& spec) {
  namespace fs = std::filesystem;
  if (spec.find('/') != std::string::npos || fs::path(spec).extension() == ".so") return {spec, ""};
  return plugin::resolve_plugin(spec, ".", plugin_dirs({}));
}

/// "number(1..500)", "choice(lathe|feeder)", "numbers(4)", "seconds": the type and what it allows.
std::string type_words(const plugin::ParamSpec& spec) {
  std::string out = plugin::param_type_name(spec.type);
  if (spec.type == plugin::ParamType::CHOICE && spec.choices != nullptr)
    return out + "(" + spec.choices + ")";
  if (spec.type == plugin::ParamType::NUMBERS && spec.count > 0)
    out += "(" + std::to_string(spec.count) + ")";
  const auto bound = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v);
    return std::string(text);
  };
  if (std::isfinite(spec.min) || std::isfinite(spec.max))
    out += "[" + bound(spec.min) + ".." + bound(spec.max) + "]";
  return out;
}

int describe(const std::string& spec, bool json) {
  const auto where = find_plugin(spec);
  if (!where.error.empty()) {
    std::cerr << "cellnet device: " << where.error << "\n";
    return REFUSED;
  }
  const auto opened = plugin::open_plugin(where.path);
  if (!opened.library) {
    std::cerr << "cellnet device: " << opened.error << "\n";
    return REFUSED;
  }
  const auto table = opened.library->parameters();
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& p : table.value_or(std::vector<plugin::ParamSpec>{})) {
      nlohmann::ordered_json row = {{"name", p.name},
                                    {"type", plugin::param_type_name(p.type)},
                                    {"default", p.default_value ? nlohmann::ordered_json(p.default_value)
                                                                : nlohmann::ordered_json(nullptr)},
                                    {"help", p.help}};
      if (std::isfinite(p.min)) row["min"] = p.min;
      if (std::isfinite(p.max)) row["max"] = p.max;
      if (p.count > 0) row["count"] = p.count;
      if (p.choices != nullptr) row["choices"] = p.choices;
      out.push_back(row);
    }
    std::cout << out.dump() << "\n";
    return OK;
  }
  if (!table) {
    std::cout << where.path << ": declares no parameter table (its parameters are not checked)\n";
    return OK;
  }
  std::size_t name_width = 0;
  std::size_t type_width = 0;
  std::size_t default_width = 1;
  for (const auto& p : *table) {
    name_width = std::max(name_width, std::string_view(p.name).size());
    type_width = std::max(type_width, type_words(p).size());
    default_width = std::max(default_width, std::string_view(p.default_value ? p.default_value : "-").size());
  }
  for (const auto& p : *table) {
    const std::string fields[] = {p.name, type_words(p), p.default_value ? p.default_value : "-"};
    const std::size_t widths[] = {name_width, type_width, default_width};
    for (std::size_t i = 0; i < 3; ++i)
      std::cout << fields[i] << std::string(widths[i] - fields[i].size() + 2, ' ');
    std::cout << p.help << "\n";
  }
  return OK;
}

class DeviceCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("device",
                                   "Host one device plugin of a running cell in this process "
                                   "(the supervisor starts these for `mode: process`), or, with "
                                   "--describe, list the parameters a plugin takes");
    sub->add_option("--cell", options_.cell, "cell name (required unless --describe)");
    sub->add_option("--name", options_.name,
                    "device name in the cell configuration (required unless --describe)");
    sub->add_option(
        "--plugin", options_.plugin,
        "plugin library (default: the configuration's); with --describe a path, or a name such as "
        "`timer` found beside this program");
    sub->add_flag("--describe", describe_,
                  "print the plugin's parameters, one per line: name, type, default (- for none), help");
    sub->add_flag("--json", json_,
                  R"(with --describe: a JSON array of {"name", "type", "default", "help", ...})");
    return sub;
  }
  int run() override {
    if (describe_) {
      if (options_.plugin.empty()) {
        std::cerr << "cellnet device: --describe needs --plugin LIB\n";
        return USAGE;
      }
      return describe(options_.plugin, json_);
    }
    if (options_.cell.empty() || options_.name.empty() || json_) {
      std::cerr << "cellnet device: --cell and --name are required (--json goes with --describe)\n";
      return USAGE;
    }
    struct sigaction action {};
    action.sa_handler = on_device_stop;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return exit_code(runtime::run_device(options_, std::cerr));
  }

 private:
  runtime::DeviceOptions options_;
  bool describe_ = false;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_device_command() {
  return std::make_unique<DeviceCommand>();
}

}  // namespace cellnet::cli
