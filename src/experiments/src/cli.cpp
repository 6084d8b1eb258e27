#include "experiments/cli.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <iomanip>

#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "experiments/sweep.hpp"
#include "report_command.hpp"
#include "sweep_command.hpp"
#include "trace_commands.hpp"
#include "world_command.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

constexpr int kBadInput = 2;
constexpr int kFailed = 3;

const char* const kUsage =
    "usage: cera run [SCENARIO] [--out DIR] [--seed N] [--duration S] [--model NAME]\n"
    "                [--mode lockstep|fast|realtime] [--workers N] [--trace LEVEL] [--no-video]\n"
    "                [--random-start] [--no-report]\n"
    "                [--set PATH=VALUE]...\n"
    "       cera sweep SWEEP.xml [--out DIR] [-j N] [--shard K/N] [--resume]\n"
    "       cera sweep --merge DIR\n"
    "       cera compare [SCENARIO] [--models A,B,...] [--seeds LIST] [--out DIR] [-j N]\n"
    "                [--duration S] [--mode M] [--workers N] [--trace LEVEL] [--no-video]\n"
    "                [--random-start]\n"
    "                [--set PATH=VALUE]...\n"
    "       cera trace DIR --at T | --why ID | --type TYPE [--from T0] [--to T1]\n"
    "       cera export DIR --mcap OUT.mcap\n"
    "       cera report DIR\n"
    "       cera world generate OUT.yaml [--width-m W] [--height-m H] [--seed N] [--speckle P]\n"
    "       cera models\n"
    "       cera help\n";

// Flags that set one parameter: flag -> parameter path.
struct ParameterFlag {
  const char* flag;
  const char* path;
  bool compare;  // also a flag of `cera compare` (which sets the seeds and models itself)
};
constexpr ParameterFlag kParameterFlags[] = {
    {"--seed", "run.seed", false},       {"--duration", "run.duration_s", true}, {"--model", "model.name", false},
    {"--mode", "run.mode", true},        {"--workers", "cranium.workers", true}, {"--trace", "trace.level", true},
    {"--trace-format", "trace.format", true},
};

std::string help_text() {
  std::string text = kUsage;
  text +=
      "\n"
      "cera run: runs one episode and writes its folder (scenario.xml, trace.jsonl.zst and trace.index.json, coverage.csv,\n"
      "map.png, coverage.png, video.mp4, report.html unless --no-report, metrics.json last). SCENARIO is a file or the name of a\n"
      "built-in scenario (" + builtin_scenarios_dir().string() + "/NAME.xml); default: default.xml.\n"
      "Flags override the scenario; --set PATH=VALUE sets any parameter by its path:\n";
  for (const std::string& path : parameter_paths()) text += "  " + path + "\n";
  text += "Exit codes: 0 completed, 2 bad input, 4 failed_expectations, 3 any other end (diverged, model_error,\n"
          "interrupted, io_error, ...). --out DIR: a new or empty folder, or an episode folder of cera's.\n"
          "cera sweep: runs a sweep file's grid (schema: scenarios/sweeps/sonar_noise.xml), each episode in\n"
          "its own process, N at a time, into DIR (default results/sweep-<name>/): one folder per episode,\n"
          "summary.csv, aggregate.csv (mean, sd, 95% CI per condition), paired.csv (each condition minus the\n"
          "one with the first value of the first <vary>, seed by seed) and plots. --resume reruns only the\n"
          "episodes without a complete result; --shard K/N runs the K-th of N parts (episode i when\n"
          "i % N == K - 1), and --merge DIR then builds the summary from every part's folders.\n"
          "cera compare: each model on the same scenario and seeds (a sweep over model.name; default\n"
          "--models null,curiosity,frontier --seeds 1-10, DIR results/compare-<scenario name>/); prints\n"
          "the Markdown tables (also compare.md in DIR): each model, and each model minus the first, seed by seed.\n"
          "Exit codes of sweep, compare and sweep --merge: 0 every episode complete, 2 bad input, 3 otherwise.\n"
          "cera trace: questions an episode's trace through its index: --at T (seconds) the competition\n"
          "nearest T in each workspace (candidates, activations, winners); --why ID the provenance tree of\n"
          "item ID down to raw sensor items; --type TYPE the lines of that event or item type (JSON lines),\n"
          "between --from T0 and --to T1. cera export: the trace as an MCAP file (Foxglove, Lichtblick).\n"
          "Exit codes of trace and export: 0, 2 bad input (a missing or truncated trace or index).\n"
          "cera report: writes DIR/report.html, a page that opens from the file system: for an episode, its\n"
          "video with a timeline of the mind (coverage, model state, attention, behaviors, bumps and reflexes,\n"
          "signals, context commands), each workspace's competition, the explicit content, the model's output\n"
          "and provenance trees; for a sweep or comparison folder, its tables, plots and links to each episode's\n"
          "report. Episodes, sweeps and comparisons write it themselves. Exit codes: 0, 2 bad input, 3 unwritable.\n"
          "cera world generate: writes a seeded building, OUT.yaml and OUT.png, that <world map=...> loads\n"
          "(defaults: 20 m x 15 m, seed 1, speckle 0; speckle P in [0, 1] adds specks, ragged walls, gaps).\n"
          "cera models: lists the cognitive models.\n";
  return text;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    items.push_back(text.substr(begin, comma - begin));
    begin = comma + 1;
  }
  return items;
}

// The sweep tests' crashing episode (cli.hpp): a segfault before the episode starts.
void crash_if_asked(const Scenario& scenario) {
  const char* seed = std::getenv("CERA_TEST_CRASH_SEED");
  if (seed && std::string_view(seed) == std::to_string(scenario.seed)) {
    // The default action, so that the process dies of the signal even where a sanitizer has a
    // SIGSEGV handler installed (ASan would report it and exit 1 instead).
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
}

// The summary line on `out`, and on `err` why the episode did not complete.
void report(const EpisodeResult& r, std::ostream& out, std::ostream& err) {
  const EpisodeMetrics& m = r.metrics;
  out << m.status << ": " << m.scenario << " (" << m.world << ", " << m.model << ", seed " << m.seed << ", " << m.mode
      << "): coverage " << detail::format_number(std::round(m.coverage_final * 1000.0) / 1000.0) << " after "
      << detail::format_number(m.sim_time_s) << " s simulated, " << detail::format_number(std::round(m.wall_time_s * 10.0) / 10.0)
      << " s wall -> " << r.out_dir.string() << "\n";
  if (r.status != EpisodeStatus::completed) err << "cera: " << m.status << ": " << m.message << "\n";
  if (m.video.error) err << "cera: video dropped: " << *m.video.error << "\n";
  if (const std::optional<std::string> shortfall = cycle_shortfall(m.cycles, m.cycles_due)) {
    if (r.status != EpisodeStatus::model_hung && r.status != EpisodeStatus::model_error) err << "cera: warning: " << *shortfall << "\n";
  }
  out.flush();
  err.flush();
}

}  // namespace

CommandLine parse_command_line(const std::vector<std::string>& args) {
  CommandLine c;
  if (args.empty()) throw UsageError("no command given (expected run, sweep, compare, trace, export, report, world, models or help)");
  const std::string& command = args[0];
  if (command == "help" || command == "--help" || command == "-h") return c;
  if (command == "models") {
    if (args.size() > 1) throw UsageError("models: unexpected argument '" + args[1] + "'");
    c.command = CommandLine::Command::models;
    return c;
  }
  if (command == "run") {
    c.command = CommandLine::Command::run;
  } else if (command == "sweep") {
    c.command = CommandLine::Command::sweep;
  } else if (command == "compare") {
    c.command = CommandLine::Command::compare;
  } else {
    throw UsageError("unknown command '" + command + "' (expected run, sweep, compare, trace, export, report, world, models or help)");
  }
  const bool run = c.command == CommandLine::Command::run;
  const bool sweep = c.command == CommandLine::Command::sweep;
  const bool compare = c.command == CommandLine::Command::compare;
  bool sweep_flags = false;  // flags that a --merge does not take

  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> inline_value;  // --flag=value, -jN
    if (flag.starts_with("--") && flag.find('=') != std::string::npos) {
      inline_value = flag.substr(flag.find('=') + 1);
      flag = flag.substr(0, flag.find('='));
    } else if (flag.starts_with("-j") && flag.size() > 2) {
      inline_value = flag.substr(2);
      flag = "-j";
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw UsageError(flag + ": expected a value");
      // `--out --no-video` took the flag for the folder's name (a value that starts so: --out=--x)
      if (args[i + 1].starts_with("--")) throw UsageError(flag + ": expected a value, got the option '" + args[i + 1] + "'");
      return args[++i];
    };
    const auto unknown = [&] { return UsageError(command + ": unknown option '" + flag + "'"); };
    if (flag == "--help" || flag == "-h") {
      c.command = CommandLine::Command::help;
      return c;
    }
    if (flag == "--out") {
      c.out_dir = value();
      if (c.out_dir->empty()) throw UsageError("--out: expected a folder");
      sweep_flags = true;
      continue;
    }
    if (flag == "-j" || flag == "--jobs") {
      if (run) throw unknown();
      const std::string text = value();
      try {
        c.jobs = static_cast<int>(detail::parse_integer(text, 1, 1024));
      } catch (const std::invalid_argument& e) {
        throw UsageError(flag + ": " + e.what());
      }
      sweep_flags = true;
      continue;
    }
    if (flag == "--shard" || flag == "--resume" || flag == "--merge") {
      if (!sweep) throw unknown();
      if (flag == "--resume") {
        if (inline_value) throw UsageError("--resume takes no value");
        c.resume = true;
        sweep_flags = true;
      } else if (flag == "--merge") {
        c.merge_dir = value();
        if (c.merge_dir->empty()) throw UsageError("--merge: expected a sweep folder");
      } else {
        try {
          const Shard shard = parse_shard(value());
          c.shard_index = shard.index;
          c.shard_count = shard.count;
        } catch (const std::invalid_argument& e) {
          throw UsageError(std::string("--shard: ") + e.what());
        }
        sweep_flags = true;
      }
      continue;
    }
    if (flag == "--models" || flag == "--seeds") {
      if (!compare) throw unknown();
      const std::string text = value();
      if (flag == "--models") {
        c.models = split_list(text);
        for (const std::string& m : c.models) {
          if (m.empty()) throw UsageError("--models: expected model names separated by commas, got '" + text + "'");
        }
      } else {
        try {
          c.seeds = parse_seed_list(text);
        } catch (const std::invalid_argument& e) {
          throw UsageError(std::string("--seeds: ") + e.what());
        }
      }
      continue;
    }
    if (flag == "--no-report") {
      if (!run) throw unknown();
      if (inline_value) throw UsageError("--no-report takes no value");
      c.report = false;
      continue;
    }
    if (flag == "--no-video") {
      if (sweep) throw unknown();
      if (inline_value) throw UsageError("--no-video takes no value");
      c.overrides.push_back({"video.enabled", "false", "--no-video"});
      continue;
    }
    if (flag == "--random-start") {
      if (sweep) throw unknown();
      if (inline_value) throw UsageError("--random-start takes no value");
      c.overrides.push_back({"start.random", "true", "--random-start"});
      continue;
    }
    if (flag == "--set") {
      if (sweep) throw unknown();
      const std::string assignment = value();
      const std::size_t eq = assignment.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--set: expected PATH=VALUE, got '" + assignment + "'");
      const std::string path = assignment.substr(0, eq);
      if (compare && (path == "run.seed" || path == "model.name")) {
        throw UsageError("compare: --set " + path + " is not allowed (use --seeds and --models)");
      }
      c.overrides.push_back({path, assignment.substr(eq + 1), "--set " + path});
      continue;
    }
    bool known = false;
    for (const ParameterFlag& f : kParameterFlags) {
      if (flag == f.flag && (run || (compare && f.compare))) {
        c.overrides.push_back({f.path, value(), f.flag});
        known = true;
        break;
      }
    }
    if (known) continue;
    if (flag.starts_with("-")) throw unknown();
    std::optional<std::string>& positional = c.scenario;
    if (sweep) {
      if (c.sweep_file) throw UsageError("sweep: more than one sweep file given ('" + c.sweep_file->string() + "', '" + flag + "')");
      c.sweep_file = flag;
      continue;
    }
    if (positional) throw UsageError(command + ": more than one scenario given ('" + *positional + "', '" + flag + "')");
    positional = flag;
  }
  if (sweep) {
    if (c.merge_dir && (c.sweep_file || sweep_flags)) {
      throw UsageError("sweep --merge DIR takes no sweep file and no other option");
    }
    if (!c.merge_dir && !c.sweep_file) throw UsageError("sweep: expected a sweep file (or --merge DIR)");
  }
  return c;
}

std::filesystem::path scenario_file(const CommandLine& command) {
  if (!command.scenario) return default_scenario_path();
  const std::filesystem::path given = *command.scenario;
  if (std::filesystem::exists(given)) return given;
  const std::filesystem::path builtin = builtin_scenarios_dir() / (given.string() + ".xml");
  if (given.extension() != ".xml" && given.parent_path().empty() && std::filesystem::exists(builtin)) return builtin;
  throw ScenarioError(given.string() + ": no such scenario file (nor a built-in scenario of that name)");
}

Scenario scenario_for(const CommandLine& command, const cera::ModelRegistry& models) {
  Scenario s = load_scenario(scenario_file(command), models);
  for (const ParameterOverride& o : command.overrides) set_parameter(s, o.path, o.value, o.origin, std::filesystem::current_path(), models);
  return s;
}

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop,
            const std::atomic<bool>* hurry) {
  if (!args.empty() && args[0] == "world") return detail::run_world_command(args, out, err);
  if (!args.empty() && (args[0] == "trace" || args[0] == "export" || args[0] == "report")) {  // their own arguments
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "report") return detail::run_report_command(rest, out, err);
    return args[0] == "trace" ? detail::run_trace_command(rest, out, err) : detail::run_export_command(rest, out, err);
  }
  CommandLine command;
  try {
    command = parse_command_line(args);
  } catch (const UsageError& e) {
    err << "cera: " << e.what() << "\n" << kUsage;
    return kBadInput;
  }

  if (command.command == CommandLine::Command::help) {
    out << help_text();
    return 0;
  }
  if (command.command == CommandLine::Command::models) {
    const std::vector<const cera::ModelInfo*> models = cera::ModelRegistry::builtin().list();
    std::size_t width = 0;
    for (const cera::ModelInfo* m : models) width = std::max(width, m->name.size());
    for (const cera::ModelInfo* m : models) out << std::left << std::setw(static_cast<int>(width) + 2) << m->name << m->description << "\n";
    // a family's line: its prefix and what follows it in a member's name (python:FILE.py:CLASS)
    for (const cera::ModelRegistry::Family& f : cera::ModelRegistry::builtin().families()) out << f.description << "\n";
    return 0;
  }

  if (command.command == CommandLine::Command::sweep) return detail::run_sweep_command(command, out, err, stop, hurry);
  if (command.command == CommandLine::Command::compare) return detail::run_compare_command(command, out, err, stop, hurry);

  try {
    const Scenario scenario = scenario_for(command);
    crash_if_asked(scenario);
    EpisodeOptions options;
    options.out_dir = command.out_dir ? *command.out_dir : default_out_dir(scenario);
    options.stop = stop;
    options.hurry = hurry;
    options.on_hang = [&](const EpisodeResult& r) { report(r, out, err); };
    options.write_report = command.report;
    const EpisodeResult r = run_episode(scenario, options);
    report(r, out, err);
    return exit_code(r.status);
  } catch (const ScenarioError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const OutputError& e) {  // not even metrics.json could be written
    err << "cera: io_error: " << e.what() << "\n";
    return kFailed;
  } catch (const std::exception& e) {
    err << "cera: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace experiments
