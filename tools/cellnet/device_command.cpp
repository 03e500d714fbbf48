// `cellnet device --cell NAME --name DEV [--plugin LIB]`: host one device plugin in its own process.
#include <csignal>
#include <iostream>

#include "cellnet/runtime/run.hpp"
#include "cellnet/runtime/device_main.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

extern "C" void on_device_stop(int) { runtime::request_device_stop(); }

class DeviceCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("device", "Host one device plugin of a running cell in this process "
                                             "(the supervisor starts these for `mode: process`)");
    sub->add_option("--cell", options_.cell, "cell name")->required();
    sub->add_option("--name", options_.name, "device name in the cell configuration")->required();
    sub->add_option("--plugin", options_.plugin, "plugin library (default: the configuration's)");
    return sub;
  }
  int run() override {
    struct sigaction action {};
    action.sa_handler = on_device_stop;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return runtime::run_device(options_, std::cerr);
  }

 private:
  runtime::DeviceOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_device_command() { return std::make_unique<DeviceCommand>(); }

}  // namespace cellnet::cli
