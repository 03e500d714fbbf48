// `cellnet analyze NET`: reachability, deadlocks with witnesses, liveness, contact, conflicts, invariants.
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/composition.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/equivalence.hpp"
#include "cellnet/analysis/report.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

/// Reads `--gates FILE`: one `SIGNAL: true|false` (or `SIGNAL=true|false`) per line, `#` starts a comment.
bool read_gates(const std::string& path, std::map<std::string, bool>& out) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << path << ": cannot open the gates file\n";
    return false;
  }
  std::string line;
  int number = 0;
  bool ok = true;
  while (std::getline(in, line)) {
    ++number;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t\r");
      if (b == std::string::npos) return std::string{};
      const auto e = s.find_last_not_of(" \t\r");
      return s.substr(b, e - b + 1);
    };
    line = trim(line);
    if (line.empty()) continue;
    auto sep = line.find_first_of(":=");
    // A gate name may itself hold ':' (done:P); the value follows the last separator.
    sep = line.find_last_of(":=");
    if (sep == std::string::npos) {
      std::cerr << path << ":" << number << ": expected SIGNAL: true|false\n";
      ok = false;
      continue;
    }
    const std::string name = trim(line.substr(0, sep));
    const std::string value = trim(line.substr(sep + 1));
    if (name.empty() || (value != "true" && value != "false")) {
      std::cerr << path << ":" << number << ": expected SIGNAL: true|false, not '" << line << "'\n";
      ok = false;
      continue;
    }
    out[name] = value == "true";
  }
  return ok;
}

class AnalyzeCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("analyze", "Explore the reachability graph; report deadlocks, liveness, safeness, "
                                              "contact, conflicts, token-free loops and invariants");
    sub->add_option("NET", net_, "net file (.yaml, .pnml)");
    sub->add_option("--composed", composed_,
                    "analyse the composition of split nets (a folder or its composition.yaml, written by "
                    "`cellnet export --split-by controller`) and compare it with the original net");
    sub->add_flag("--json", json_, "print one JSON object");
    sub->add_option("--semantics", semantics_, "firing rule: ce (capacities, paper eq. 1) or pt")
        ->check(CLI::IsMember({"ce", "pt"}));
    sub->add_option("--max-states", max_states_, "stop and report partial beyond this many states (0: no limit)");
    sub->add_option("--threads", threads_, "exploration threads (the same answers for any count)")
        ->check(CLI::Range(1U, 256U));
    sub->add_option("--require", require_, "fail with exit 4 unless these hold: deadlock-free,live,safe,contact-free,equivalent "
                                      "(equivalent: with --composed)")
        ->delimiter(',')
        ->check(CLI::IsMember({"deadlock-free", "live", "safe", "contact-free", "equivalent"}));
    sub->add_option("--gates", gates_file_, "file fixing some gates: one SIGNAL: true|false per line");
    sub->add_flag("-q,--quiet", quiet_, "no progress line on stderr");
    return sub;
  }

  int run() override {
    if (net_.empty() == composed_.empty()) {
      std::cerr << "cellnet analyze: give either NET or --composed DIR\n";
      return USAGE;
    }
    std::optional<net::Net> original;
    std::optional<net::Net> net;
    if (!composed_.empty()) {
      auto loaded = analysis::load_composition(composed_);
      if (!loaded.ok()) {
        std::cerr << loaded.diagnostics.to_string();
        return REFUSED;
      }
      net = std::move(loaded.composed);
      original = std::move(loaded.original);
      net_ = composed_;
    } else {
      auto loaded = net::load_net(net_);
      if (!loaded.ok()) {
        std::cerr << loaded.diagnostics.to_string();
        return REFUSED;
      }
      net = std::move(loaded.net);
    }
    net::Semantics semantics = net->semantics;
    if (!semantics_.empty()) semantics = *net::parse_semantics(semantics_);
    analysis::AnalysisOptions options;
    options.max_states = max_states_;
    options.threads = threads_;
    if (!gates_file_.empty() && !read_gates(gates_file_, options.fixed_gates)) return REFUSED;
    auto compiled = net::compile(*net, semantics);
    for (const auto& [name, value] : options.fixed_gates) {
      if (compiled->find_signal(name) < 0) {
        std::cerr << gates_file_ << ": gate '" << name << "' is no signal of " << net_ << "\n";
        return REFUSED;
      }
    }
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    if (!quiet_) {
      options.progress = [&](std::uint64_t states, std::uint64_t edges, std::size_t bytes) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::seconds(2)) return;
        last = now;
        const double secs = std::chrono::duration<double>(now - start).count();
        std::cerr << "analyze: " << states << " states, " << edges << " edges, "
                  << static_cast<std::uint64_t>(static_cast<double>(states) / secs) << " states/s, "
                  << bytes / (1024 * 1024) << " MiB store\n";
      };
    }
    const analysis::AnalysisReport report = analysis::analyze(*compiled, options);
    std::optional<analysis::EquivalenceReport> equivalence;
    if (original) equivalence = analysis::check_equivalence(*net::compile(*original, semantics), *compiled, max_states_);
    if (json_) {
      auto j = nlohmann::ordered_json::parse(analysis::to_json(report));
      if (!composed_.empty()) {
        j["composition"] = equivalence ? nlohmann::ordered_json::parse(analysis::to_json(*equivalence))
                                       : nlohmann::ordered_json(nullptr);
      }
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << analysis::to_text(report);
      if (equivalence) std::cout << analysis::to_text(*equivalence);
    }
    bool failed = false;
    for (const auto& property : require_) {
      bool holds = false;
      if (property == "deadlock-free") holds = report.deadlock.has_value() && !*report.deadlock;
      if (property == "live") holds = report.live.value_or(false);
      if (property == "safe") holds = report.safe.value_or(false);
      if (property == "contact-free") holds = !report.partial && report.contact_count == 0;
      if (property == "equivalent") holds = equivalence && equivalence->equivalent.value_or(false);
      if (!holds) {
        std::cerr << net_ << ": required property '" << property << "' does not hold"
                  << (report.partial ? " (or could not be shown: the search was partial)" : "") << "\n";
        failed = true;
      }
    }
    return failed ? REQUIREMENT : OK;
  }

 private:
  std::string net_;
  std::string composed_;
  bool json_ = false;
  std::string semantics_;
  std::uint64_t max_states_ = 20'000'000;
  unsigned threads_ = 1;
  std::vector<std::string> require_;
  std::string gates_file_;
  bool quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> make_analyze_command() { return std::make_unique<AnalyzeCommand>(); }

}  // namespace cellnet::cli
