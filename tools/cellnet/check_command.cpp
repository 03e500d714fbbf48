// `cellnet check NET...`: validate nets, every error as FILE:LINE:COL: message.
#include <iostream>

#include "cellnet/net/load.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

class CheckCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("check", "Validate net files; print every error as FILE:LINE:COL: message");
    sub->add_option("NET", nets_, "net files (.yaml, .pnml)")->required();
    sub->add_flag("-q,--quiet", quiet_, "print only errors");
    return sub;
  }

  int run() override {
    bool all_ok = true;
    for (const auto& path : nets_) {
      auto result = net::load_net(path);
      if (result.ok()) {
        if (!quiet_) {
          std::cout << path << ": ok (" << result.net->places.size() << " places, "
                    << result.net->transitions.size() << " transitions after expansion)\n";
        }
      } else {
        all_ok = false;
        std::cerr << result.diagnostics.to_string();
      }
    }
    return all_ok ? OK : REFUSED;
  }

 private:
  std::vector<std::string> nets_;
  bool quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> make_check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace cellnet::cli
