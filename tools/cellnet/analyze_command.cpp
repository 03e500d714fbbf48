// SPDX-License-Identifier: Apache-2.0
// `cellnet analyze NET`: reachability, deadlocks with witnesses, liveness, contact, conflicts, invariants.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/composition.hpp"
#include "cellnet/analysis/compositional.hpp"
#include "cellnet/analysis/contest_formulas.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/equivalence.hpp"
#include "cellnet/analysis/refinement.hpp"
#include "cellnet/analysis/report.hpp"
#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/suggest.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/net/io/dot_writer.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"
#include "progress_line.hpp"

namespace cellnet::cli {
namespace {

/// Reads `--gates FILE`: one `SIGNAL: true|false` (or `SIGNAL=true|false`) per line, `#` starts a comment.
bool read_gates(const std::string& path, std::map<std::string, bool>& out) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << base::format_compiler_style({{path}, "cannot open the gates file"}) << "\n";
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
      std::cerr << base::format_compiler_style({{path, number}, "expected SIGNAL: true|false"}) << "\n";
      ok = false;
      continue;
    }
    const std::string name = trim(line.substr(0, sep));
    const std::string value = trim(line.substr(sep + 1));
    if (name.empty() || (value != "true" && value != "false")) {
      std::cerr << base::format_compiler_style({{path, number}, "expected SIGNAL: true|false, not '" + line + "'"})
                << "\n";
      ok = false;
      continue;
    }
    out[name] = value == "true";
  }
  return ok;
}

/// Set by SIGINT/SIGTERM while a search runs: the search stops and what it knows is printed.
std::atomic<bool> interrupted{false};

void stop_the_search(int signal) {
  interrupted.store(true, std::memory_order_relaxed);
  // A second Ctrl-C ends the program the ordinary way.
  std::signal(signal, SIG_DFL);
}

/// Catches SIGINT and SIGTERM for its lifetime, restoring what was there before.
class InterruptScope {
 public:
  InterruptScope() {
    interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = stop_the_search;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// The machine's memory in bytes (0 when unknown).
std::size_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : 0;
}

/// Parses `--max-memory`: bytes with an optional K, M, G or T suffix (powers of 1024), or a percentage of the
/// machine's memory ("80%"). nullopt when malformed.
std::optional<std::size_t> parse_memory(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t digits = 0;
  while (digits < text.size() && (std::isdigit(static_cast<unsigned char>(text[digits])) != 0 || text[digits] == '.')) {
    ++digits;
  }
  if (digits == 0) return std::nullopt;
  double value = 0;
  try {
    std::size_t used = 0;
    value = std::stod(text.substr(0, digits), &used);
    if (used != digits) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(digits);
  for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit == "B") unit.clear();
  if (!unit.empty() && unit.back() == 'B' && unit.size() == 2) unit.pop_back();  // "MB", "GB"
  double bytes = value;
  if (unit == "%") {
    if (value <= 0 || value > 100) return std::nullopt;
    bytes = static_cast<double>(physical_memory()) * value / 100;
  } else if (unit == "K") {
    bytes *= 1024.0;
  } else if (unit == "M") {
    bytes *= 1024.0 * 1024;
  } else if (unit == "G") {
    bytes *= 1024.0 * 1024 * 1024;
  } else if (unit == "T") {
    bytes *= 1024.0 * 1024 * 1024 * 1024;
  } else if (!unit.empty()) {
    return std::nullopt;
  }
  if (bytes < 1 || bytes > 1e18) return std::nullopt;
  return static_cast<std::size_t>(bytes);
}

/// What `--require NAME` asks of the search (0 for `equivalent`, which the composition check answers).
std::uint32_t required_question(const std::string& name) {
  if (name == "deadlock-free") return analysis::question::DEADLOCK;
  if (name == "live") return analysis::question::LIVE;
  if (name == "safe") return analysis::question::SAFE;
  if (name == "contact-free") return analysis::question::CONTACT;
  return 0;
}

/// The tail of a search's progress line: "N states/s, M MiB in use" (rate over `seconds` of this search).
std::string pace_text(std::uint64_t states, double seconds) {
  const auto rate = seconds > 0 ? static_cast<std::uint64_t>(static_cast<double>(states) / seconds) : 0;
  return std::to_string(rate) + " states/s, " + std::to_string(analysis::resident_bytes() / (1024 * 1024)) +
         " MiB in use";
}

const std::vector<std::string> BUILT_IN_REQUIREMENTS = {"deadlock-free", "live", "safe", "contact-free", "equivalent",
                                                         "refinement"};

/// What `--require` may name with `--compositional`.
const std::vector<std::string> COMPOSITIONAL_REQUIREMENTS = {"deadlock-free", "live", "safe", "refinement"};

/// States each macro's block explores at most when --max-states is not given.
constexpr std::uint64_t REFINEMENT_MAX_STATES = 1'000'000;

/// What `--require deadlock-free`, `live` or `safe` finds in a search's answers (nullopt for other names, or
/// when the answer is unknown).
std::optional<bool> search_requirement(const std::string& property, const std::optional<bool>& deadlock,
                                       const std::optional<bool>& live, const std::optional<bool>& safe) {
  if (property == "deadlock-free") return deadlock ? std::optional<bool>(!*deadlock) : std::nullopt;
  if (property == "live") return live;
  if (property == "safe") return safe;
  return std::nullopt;
}

/// Prints every macro that is no proper refinement as `FILE:LINE:COL: warning: message` on stderr, as check does.
void print_improper(const std::vector<analysis::RefinementCheck>& checks) {
  for (const auto& c : checks) {
    if (!c.proper.value_or(false)) std::cerr << base::format_compiler_style({c.where, analysis::describe(c)}, base::Severity::WARNING) << "\n";
  }
}

class AnalyzeCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("analyze", "Explore the reachability graph; report deadlocks, liveness, safeness, "
                                              "contact, conflicts, token-free loops, invariants and the net's "
                                              "properties. With --require, --property or --only it computes only "
                                              "what those need and stops as soon as they are decided");
    sub->add_option("NET", net_, "net file (.yaml, .pnml)");
    sub->add_option("--composed", composed_,
                    "analyse the composition of split nets (a folder or its composition.yaml, written by "
                    "`cellnet export --split-by controller`) and compare it with the original net");
    sub->add_flag("--json", json_, "print one JSON object");
    sub->add_option("--semantics", semantics_, "firing rule: ce (capacities, paper eq. 1) or pt")
        ->check(CLI::IsMember({"ce", "pt"}));
    sub->add_option("--only", only_,
                    "answer only these (comma-separated): deadlock, safe, live, quasi-live, reversible, "
                    "stable-marking, contact, conflicts, properties, invariants")
        ->delimiter(',')
        ->allow_extra_args(false)  // `--only deadlock NET`: the net is not a second question
        ->check(CLI::IsMember(analysis::question_names()));
    sub->add_option("--property", property_names_,
                    "answer only these properties of the net file's `properties:` section (comma-separated names)")
        ->delimiter(',')
        ->allow_extra_args(false);
    sub->add_option("--formulas", formula_files_,
                    "decide the Model Checking Contest formulas of these files (ReachabilityCardinality, "
                    "ReachabilityFireability, UpperBounds .xml; comma-separated or repeated) and print one "
                    "`FORMULA <id> TRUE|FALSE|<bound> TECHNIQUES ...` line each (in --json: `formulas`)")
        ->delimiter(',')
        ->allow_extra_args(false);  // `--formulas F.xml MODEL.pnml`: the model is not a second formula file
    sub->add_option("--max-states", max_states_,
                    "stop, and report partial, once this many states are stored (default 0: no limit; the "
                    "memory and time limits still apply)");
    sub->add_option("--max-memory", max_memory_text_,
                    "stop, and report partial, once the process holds this much memory: bytes with K, M, G or T, "
                    "or a share of the machine's memory like 50% (default 80%)");
    sub->add_option("--time-limit", time_limit_, "stop, and report partial, after this many seconds")
        ->check(CLI::PositiveNumber);
    sub->add_option("--threads", threads_, "exploration threads (the same answers for any count)")
        ->check(CLI::Range(1U, 256U));
    sub->add_option("--require", require_,
                    "fail with exit 4 unless these hold: deadlock-free, live, safe, contact-free, equivalent "
                    "(with --composed), refinement (every macro place's subnet is a proper refinement) or the "
                    "name of a property of the net file")
        ->delimiter(',')
        ->allow_extra_args(false);
    sub->add_option("--por", por_,
                    "stubborn-set partial-order reduction where it keeps the answers asked (deadlocks and "
                    "properties only): on (default) or off")
        ->check(CLI::IsMember({"on", "off"}));
    sub->add_flag("--compositional", compositional_,
                  "analyse the net with its macro places kept as places and each subnet on its own, and conclude "
                  "safe, deadlock and live for the expanded net (when every macro is a proper refinement that "
                  "meets the net only at its entry and exit); --require takes deadlock-free, live, safe, refinement");
    sub->add_option("--reduce", reduce_,
                    "structural reduction where it keeps the answers asked: a structural proof of deadlock freedom, "
                    "implicit places, dead transitions, post- and pre-agglomeration for deadlocks alone, implicit "
                    "places no property reads for properties and "
                    "formulas; on (default) or off")
        ->check(CLI::IsMember({"on", "off"}));
    sub->add_option("--gates", gates_file_, "file fixing some gates: one SIGNAL: true|false per line");
    sub->add_option("--witness-dot", witness_dot_,
                    "write the net as Graphviz DOT to FILE with the first deadlock drawn in: its witness's "
                    "transitions numbered in firing order, the arcs they use bold, the dead marking's places red "
                    "(asks for deadlocks even when --only leaves them out)");
    sub->add_flag("-q,--quiet", quiet_,
                  "no progress lines on stderr (they are shown only when stderr is a terminal: the state space "
                  "search, and with --composed each phase of the equivalence check)");
    sub->add_flag("--progress", progress_always_, "progress lines on stderr even when it is not a terminal (a log)");
    return sub;
  }

  int run() override {
    if (net_.empty() == composed_.empty()) {
      std::cerr << "cellnet analyze: give either NET or --composed DIR\n";
      return USAGE;
    }
    if (compositional_) {
      if (const int refused = compositional_usage(); refused != OK) return refused;
    }
    std::size_t max_memory = physical_memory() / 10 * 8;
    if (!max_memory_text_.empty()) {
      const auto parsed = parse_memory(max_memory_text_);
      if (!parsed) {
        std::cerr << "cellnet analyze: --max-memory '" << max_memory_text_
                  << "' is no amount of memory (write e.g. 4G, 512M or 50%)\n";
        return USAGE;
      }
      max_memory = *parsed;
    }
    std::optional<net::Net> original;
    std::optional<net::Net> net;
    std::optional<net::Net> as_written;
    if (!composed_.empty()) {
      auto loaded = analysis::load_composition(composed_);
      if (!loaded.ok()) {
        std::cerr << base::format_compiler_style(loaded.diagnostics);
        return REFUSED;
      }
      net = std::move(loaded.composed);
      original = std::move(loaded.original);
      net_ = composed_;
    } else {
      auto loaded = net::load_net(net_);
      if (!loaded.ok()) {
        std::cerr << base::format_compiler_style(loaded.diagnostics);
        return REFUSED;
      }
      net = std::move(loaded.net);
      // The refinement check needs the macro places, which expansion removed.
      as_written = net::read_net_file(net_).net;
    }
    net::Semantics semantics = net->semantics;
    if (!semantics_.empty()) semantics = *net::parse_semantics(semantics_);
    analysis::AnalysisOptions options;
    options.max_states = max_states_;
    options.max_memory = max_memory;
    options.interrupt = &interrupted;
    if (time_limit_ > 0) {
      options.deadline = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(time_limit_));
    }
    options.threads = threads_;
    options.partial_order = por_ == "on";
    options.structural = reduce_ == "on";
    if (!gates_file_.empty() && !read_gates(gates_file_, options.fixed_gates)) return REFUSED;
    auto compiled = net::compile(*net, semantics);
    for (const auto& [name, value] : options.fixed_gates) {
      if (compiled->find_signal(name) < 0) {
        std::cerr << base::format_compiler_style({{gates_file_}, "gate '" + name + "' is no signal of " + net_}) << "\n";
        return REFUSED;
      }
    }
    std::vector<analysis::RefinementCheck> refinements;
    if (as_written) {
      refinements = analysis::check_refinements(
          *as_written, {max_states_ == 0 ? REFINEMENT_MAX_STATES : max_states_, options.fixed_gates, semantics});
    }
    if (compositional_) return run_compositional(*as_written, std::move(refinements), semantics, options);
    base::Diagnostics property_problems;
    std::vector<net::Property> properties = net::bind_properties(*net, *compiled, property_problems);
    if (!property_problems.ok()) {
      std::cerr << base::format_compiler_style(property_problems);
      return REFUSED;
    }
    if (const int chosen = choose_questions(properties, options); chosen != OK) return chosen;
    std::vector<net::ContestFormula> formulas;
    if (const int read = read_formulas(*compiled, formulas); read != OK) return read;
    analysis::ask_formulas(formulas, options);
    ProgressLine progress("analyze", quiet_, progress_always_);
    if (progress.shown()) {
      options.progress = [&](std::uint64_t states, std::uint64_t edges, std::size_t) {
        progress.tick(std::to_string(states) + " states, " + std::to_string(edges) + " edges, " +
                      pace_text(states, progress.seconds()));
      };
    }
    std::optional<analysis::AnalysisReport> report;
    std::optional<analysis::EquivalenceReport> equivalence;
    {
      const InterruptScope catching;
      report = analysis::analyze(*compiled, options);
      if (original) {
        // Bounded like the search above (states, memory, the same deadline, Ctrl-C): a stopped check is partial.
        analysis::EquivalenceOptions limits;
        limits.max_states = max_states_;
        limits.max_memory = max_memory;
        limits.deadline = options.deadline;
        limits.interrupt = &interrupted;
        double phase_start = 0;
        equivalence = analysis::check_equivalence(
            *net::compile(*original, semantics), *compiled, limits,
            [&progress, &phase_start](std::string_view phase, std::uint64_t states) {
              if (phase == "comparing") {
                progress.begin("equivalence: comparing the two state spaces (" + std::to_string(states) +
                               " composed states)");
                return;
              }
              if (states == 0) phase_start = progress.seconds();
              const std::string what = "equivalence: exploring the " + std::string(phase) + " net, " +
                                       std::to_string(states) + " states, " +
                                       pace_text(states, progress.seconds() - phase_start);
              if (states == 0) {
                progress.begin(what);
              } else {
                progress.tick(what);
              }
            });
      }
    }
    if (!witness_dot_.empty() && !write_witness_dot(*compiled, *report)) return REFUSED;
    const auto answers = analysis::formula_answers(formulas, *report);
    analysis::drop_formulas(formulas, *report);
    if (json_) {
      auto j = nlohmann::ordered_json::parse(analysis::to_json(*report));
      if (!formula_files_.empty()) j["formulas"] = nlohmann::ordered_json::parse(analysis::formulas_json(answers));
      if (as_written) j["refinement"] = nlohmann::ordered_json::parse(analysis::to_json(refinements));
      if (!composed_.empty()) {
        j["composition"] = equivalence ? nlohmann::ordered_json::parse(analysis::to_json(*equivalence))
                                       : nlohmann::ordered_json(nullptr);
      }
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << analysis::formulas_text(answers);
      // --formulas alone prints the contest's lines only.
      const bool only_formulas = !formula_files_.empty() && report->questions == analysis::question::PROPERTIES &&
                                 report->properties.empty() && report->bounds.empty();
      if (report->questions != 0 && !only_formulas) std::cout << analysis::to_text(*report);
      if (equivalence) std::cout << analysis::to_text(*equivalence);
      std::cout << analysis::to_text(refinements);
    }
    bool failed = false;
    for (const auto& property : require_) {
      std::optional<bool> holds = search_requirement(property, report->deadlock, report->live, report->safe);
      if (property == "contact-free") holds = report->contact_free;
      if (property == "equivalent" && equivalence) holds = equivalence->equivalent;
      if (property == "refinement") holds = refinement_holds(refinements);
      for (const auto& p : report->properties) {
        if (p.name == property) holds = p.holds;
      }
      if (!holds.value_or(false)) {
        std::cerr << net_ << ": required property '" << property << "' "
                  << (holds ? "does not hold" : "could not be shown: the search was partial") << "\n";
        failed = true;
      }
    }
    return failed ? REQUIREMENT : OK;
  }

 private:
  /// USAGE when an option is given that `--compositional` does not answer.
  int compositional_usage() const {
    if (!composed_.empty()) {
      std::cerr << "cellnet analyze: --compositional analyses one net file with macro places, not --composed\n";
      return USAGE;
    }
    if (!only_.empty() || !property_names_.empty() || !formula_files_.empty()) {
      std::cerr << "cellnet analyze: --compositional answers safe, deadlock and live only (no --only, --property "
                   "or --formulas)\n";
      return USAGE;
    }
    for (const auto& name : require_) {
      if (std::find(COMPOSITIONAL_REQUIREMENTS.begin(), COMPOSITIONAL_REQUIREMENTS.end(), name) ==
          COMPOSITIONAL_REQUIREMENTS.end()) {
        std::cerr << "cellnet analyze: --require " << name << " is no answer of --compositional (it gives "
                  << "deadlock-free, live, safe, refinement)" << base::did_you_mean(name, COMPOSITIONAL_REQUIREMENTS)
                  << "\n";
        return USAGE;
      }
    }
    return OK;
  }

  /// Whether every macro is a proper refinement; prints the ones that are not (for --require refinement).
  static std::optional<bool> refinement_holds(const std::vector<analysis::RefinementCheck>& refinements) {
    print_improper(refinements);
    if (std::any_of(refinements.begin(), refinements.end(),
                    [](const analysis::RefinementCheck& c) { return c.proper == false; })) {
      return false;
    }
    if (!analysis::all_proper(refinements)) return std::nullopt;
    return true;
  }

  /// `--compositional`: the abstract net and the blocks, the conclusion printed, --require checked on it.
  int run_compositional(const net::Net& as_written, std::vector<analysis::RefinementCheck> refinements,
                        net::Semantics semantics, const analysis::AnalysisOptions& options) const {
    std::optional<analysis::CompositionalReport> report;
    {
      const InterruptScope catching;
      report = analysis::analyze_compositionally(as_written, std::move(refinements), semantics, options);
    }
    if (json_) {
      auto j = nlohmann::ordered_json::parse(analysis::to_json(*report));
      j["refinement"] = nlohmann::ordered_json::parse(analysis::to_json(report->blocks));
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << analysis::to_text(*report) << analysis::to_text(report->blocks);
    }
    bool failed = false;
    for (const auto& property : require_) {
      std::optional<bool> holds = search_requirement(property, report->deadlock, report->live, report->safe);
      if (property == "refinement") holds = refinement_holds(report->blocks);
      if (!holds.value_or(false)) {
        std::cerr << net_ << ": required property '" << property << "' "
                  << (holds ? "does not hold" : "could not be shown compositionally") << "\n";
        failed = true;
      }
    }
    return failed ? REQUIREMENT : OK;
  }

  /// Sets what the search answers from --only, --require and --property (everything when none is given);
  /// USAGE when a name is no property of the net.
  int choose_questions(std::vector<net::Property>& properties, analysis::AnalysisOptions& options) {
    const bool narrowed = !only_.empty() || !property_names_.empty() || !formula_files_.empty() ||
                          std::any_of(require_.begin(), require_.end(), [](const std::string& r) { return r != "equivalent"; });
    if (!narrowed) {
      const bool equivalent = std::find(require_.begin(), require_.end(), "equivalent") != require_.end();
      if (equivalent && composed_.empty()) {
        std::cerr << "cellnet analyze: --require equivalent needs --composed\n";
        return USAGE;
      }
      // `--require equivalent` alone asks nothing of the composed net's own search (the equivalence check
      // answers it, on a reduced space; the full one of a big composition need not fit).
      if (equivalent) {
        options.questions = 0;
        return OK;
      }
      options.properties = std::move(properties);
      return OK;
    }
    std::vector<std::string> property_ids;
    for (const auto& p : properties) property_ids.push_back(p.name);
    std::vector<std::string> known = BUILT_IN_REQUIREMENTS;
    known.insert(known.end(), property_ids.begin(), property_ids.end());
    std::uint32_t questions = 0;
    std::vector<std::string> wanted;
    for (const auto& name : only_) questions |= analysis::parse_question(name);
    const bool all_properties = (questions & analysis::question::PROPERTIES) != 0;
    auto want_property = [&](const std::string& name, const std::vector<std::string>& candidates,
                             const char* option) {
      if (std::find(property_ids.begin(), property_ids.end(), name) == property_ids.end()) {
        std::cerr << "cellnet analyze: " << option << " '" << name << "' is "
                  << (property_ids.empty() ? std::string("no property: ") + net_ + " states none"
                                           : "no property of " + net_)
                  << base::did_you_mean(name, candidates) << "\n";
        return false;
      }
      wanted.push_back(name);
      questions |= analysis::question::PROPERTIES;
      return true;
    };
    for (const auto& name : require_) {
      if (std::find(BUILT_IN_REQUIREMENTS.begin(), BUILT_IN_REQUIREMENTS.end(), name) != BUILT_IN_REQUIREMENTS.end()) {
        if (name == "equivalent" && composed_.empty()) {
          std::cerr << "cellnet analyze: --require equivalent needs --composed\n";
          return USAGE;
        }
        questions |= required_question(name);
      } else if (!want_property(name, known, "--require")) {
        return USAGE;
      }
    }
    for (const auto& name : property_names_) {
      if (!want_property(name, property_ids, "--property")) return USAGE;
    }
    for (auto& p : properties) {
      if (all_properties || std::find(wanted.begin(), wanted.end(), p.name) != wanted.end()) {
        options.properties.push_back(std::move(p));
      }
    }
    // The drawing needs a deadlock's witness, whatever else was asked.
    if (!witness_dot_.empty()) questions |= analysis::question::DEADLOCK;
    options.questions = questions;
    return OK;
  }

  /// --witness-dot: the net with the first deadlock's witness and dead marking drawn in (plain, with a caption
  /// saying why, when there is none).
  bool write_witness_dot(const net::CompiledNet& net, const analysis::AnalysisReport& report) const {
    net::DotHighlight highlight;
    if (!report.deadlocks.empty()) {
      const auto& dead = report.deadlocks.front();
      highlight.path = dead.witness;
      highlight.marking = dead.marking;
      std::string steps;
      for (const auto& t : dead.witness) steps += (steps.empty() ? "" : ", ") + t;
      highlight.caption = "dead marking after " + std::to_string(dead.witness.size()) + " firings" +
                          (steps.empty() ? std::string(" (the initial marking)") : ": " + steps);
    } else {
      highlight.caption = report.deadlock.has_value() ? "no deadlock: nothing to highlight"
                                                      : "no deadlock found, but the search was partial";
    }
    return write_output(witness_dot_, net::to_dot(net, highlight));
  }

  /// Reads and binds the --formulas files; REFUSED (with every problem printed) when one is wrong.
  int read_formulas(const net::CompiledNet& compiled, std::vector<net::ContestFormula>& out) const {
    base::Diagnostics problems;
    for (const auto& file : formula_files_) {
      auto read = net::read_contest_formulas_file(file);
      problems.append(read.diagnostics);
      if (read.ok() && net::bind_contest_formulas(read.formulas, compiled, problems)) {
        out.insert(out.end(), read.formulas.begin(), read.formulas.end());
      }
    }
    if (problems.ok()) return OK;
    std::cerr << base::format_compiler_style(problems);
    return REFUSED;
  }

  std::string net_;
  std::string composed_;
  bool json_ = false;
  std::string semantics_;
  std::vector<std::string> only_;
  std::vector<std::string> property_names_;
  std::vector<std::string> formula_files_;
  std::uint64_t max_states_ = 0;
  std::string max_memory_text_;
  double time_limit_ = 0;
  unsigned threads_ = 1;
  std::vector<std::string> require_;
  std::string gates_file_;
  std::string por_ = "on";
  std::string reduce_ = "on";
  bool quiet_ = false;
  bool compositional_ = false;
  std::string witness_dot_;
  bool progress_always_ = false;
};

}  // namespace

std::unique_ptr<Command> make_analyze_command() { return std::make_unique<AnalyzeCommand>(); }

}  // namespace cellnet::cli
