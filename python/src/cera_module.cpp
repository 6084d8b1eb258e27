// cera._cera, the Python package's extension: an episode run from Python as `cera run` runs it
// (python/cera/__init__.py wraps it). The episode runs on a thread of its own, without the GIL,
// while the calling thread watches for Python's signals: Ctrl-C stops the episode at its next
// cycle (status interrupted, its data kept), a second one drops the video, and the
// KeyboardInterrupt is raised once the folder is written. A Python model (python_models.hpp)
// takes the GIL on the episode's thread for each of its steps.
//
// cera.Env: an episode stepped from Python. Its core layer's model is a C++ one that hands each
// CoreInput to the Python thread and waits for the commands: the Python thread converts the
// input (with the GIL) while the episode's thread is held in the model's step, so C++ never
// calls into Python between steps. Lockstep only, and without the hang watchdog (the episode
// waits on Python, as long as Python takes).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <exception>
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "experiments/scenario.hpp"
#include "python_models.hpp"
#include "tracing/trace_reader.hpp"

namespace py = pybind11;

namespace cera_python {
namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;

// A scenario given as XML text starts with '<'; anything else is a file's path. Relative paths
// (the file, and paths inside XML text) resolve against the current folder, as for `cera run`.
experiments::Scenario scenario_of(const std::string& path_or_xml, const Settings& settings,
                                  const cera::ModelRegistry& models) {
  const std::size_t first = path_or_xml.find_first_not_of(" \t\r\n");
  const std::filesystem::path cwd = std::filesystem::current_path();
  experiments::Scenario s =
      first != std::string::npos && path_or_xml[first] == '<'
          ? experiments::parse_scenario(path_or_xml, "<scenario text>", cwd, models)
          : experiments::load_scenario(path_or_xml.empty() ? experiments::default_scenario_path()
                                                           : std::filesystem::path(path_or_xml), models);
  for (const auto& [path, value] : settings) {
    experiments::set_parameter(s, path, value, "cera.run(" + path + ")", cwd, models);
  }
  return s;
}

// The built-in models and, for a Python class given to cera.run, that class under `name`.
cera::ModelRegistry registry_with(const std::optional<std::pair<std::string, py::object>>& model) {
  cera::ModelRegistry registry = cera::ModelRegistry::builtin();
  if (model) {
    const py::object doc = model->second.attr("__doc__");
    registry.add(model->first, doc.is_none() ? "a Python model" : std::string(py::str(doc)),
                 cera_python::factory_of(model->second, cera_python::model_label_of(model->first)));
  }
  return registry;
}

// Waits for `done` with the GIL let go, checking Python's signals every 50 ms: the first one sets
// `stop` (a second one `hurry`) and its exception is kept in `interrupt`, raised by the caller.
template <class Done>
void wait_watching_signals(Done&& done, std::atomic<bool>& stop, std::atomic<bool>& hurry,
                           std::optional<py::error_already_set>& interrupt) {
  for (;;) {
    bool finished = false;
    {
      py::gil_scoped_release release;
      finished = done(std::chrono::milliseconds(50));
    }
    if (finished) return;
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set e;  // takes Python's error indicator
      if (stop.exchange(true)) hurry = true;
      if (!interrupt) interrupt.emplace(std::move(e));
    }
  }
}

// Returns (status, out_dir); the caller reads metrics.json from out_dir. `model`: a Python class
// and the name it runs under (model.name), else the scenario's model.
py::tuple run_episode(const std::string& path_or_xml, Settings settings, const std::string& out_dir,
                      std::optional<std::pair<std::string, py::object>> model, bool report) {
  const cera::ModelRegistry registry = registry_with(model);
  if (model) settings.emplace_back("model.name", model->first);
  const experiments::Scenario scenario = scenario_of(path_or_xml, settings, registry);
  experiments::EpisodeOptions options;
  options.out_dir = out_dir.empty() ? experiments::default_out_dir(scenario) : std::filesystem::path(out_dir);
  options.models = &registry;
  options.write_report = report;
  std::atomic<bool> stop{false}, hurry{false};
  options.stop = &stop;
  options.hurry = &hurry;

  std::future<experiments::EpisodeResult> episode;
  {
    py::gil_scoped_release release;  // the episode's thread builds the model, which may take it
    episode = std::async(std::launch::async, [&] { return experiments::run_episode(scenario, options); });
  }
  std::optional<py::error_already_set> interrupt;  // the first signal's exception, raised at the end
  wait_watching_signals([&](auto timeout) { return episode.wait_for(timeout) == std::future_status::ready; }, stop,
                        hurry, interrupt);
  const experiments::EpisodeResult r = episode.get();  // rethrows the episode's exception
  if (interrupt) throw std::move(*interrupt);
  return py::make_tuple(experiments::to_string(r.status), r.out_dir.string());
}

// --- cera.Env ------------------------------------------------------------------------------------

// What the episode's thread and the Python thread hand each other.
struct Channel {
  std::mutex mutex;
  std::condition_variable changed;
  const cera::CoreInput* input = nullptr;       // the step waiting for its commands
  double coverage = 0.0;                        // of input's map, against the ground truth
  std::optional<cera::CoreCommands> commands;   // the answer
  bool closing = false;                         // the Env lets go: answer nothing any more
  bool finished = false;                        // run_episode returned (or threw)
  std::function<double(const cera::OccupancyGrid&)> coverage_of;
};

class EnvModel final : public cera::CognitiveModel {
 public:
  explicit EnvModel(std::shared_ptr<Channel> channel) : channel_(std::move(channel)) {}
  cera::CoreCommands step(const cera::CoreInput& in) override {
    std::unique_lock lock(channel_->mutex);
    if (channel_->closing) return {};
    channel_->input = &in;
    channel_->coverage = in.map && in.map->grid && channel_->coverage_of ? channel_->coverage_of(*in.map->grid) : 0.0;
    channel_->changed.notify_all();
    channel_->changed.wait(lock, [&] { return channel_->commands.has_value() || channel_->closing; });
    channel_->input = nullptr;  // `in` ends with this step
    cera::CoreCommands out = channel_->commands.value_or(cera::CoreCommands{});
    channel_->commands.reset();
    return out;
  }

 private:
  std::shared_ptr<Channel> channel_;
};

constexpr const char* kEnvModel = "env";

class Env {
 public:
  Env(std::string path_or_xml, Settings settings, bool report)
      : path_or_xml_(std::move(path_or_xml)), settings_(std::move(settings)), report_(report) {
    registry_ = cera::ModelRegistry::builtin();
    registry_.add(kEnvModel, "driven step by step from Python (cera.Env)", [this](cera::ModelContext&) {
      return std::make_unique<EnvModel>(channel_);
    });
    scenario_for(std::nullopt);  // bad input now, before the first reset
  }
  ~Env() { close(); }
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // Starts an episode (ending the one running); first() then waits for its first core step.
  void reset(std::optional<std::uint64_t> seed, const std::string& out_dir) {
    close();
    experiments::Scenario s = scenario_for(seed);
    out_dir_ = out_dir.empty() ? experiments::default_out_dir(s) : std::filesystem::path(out_dir);
    channel_ = std::make_shared<Channel>();
    view_ = std::make_unique<cera_python::InputView>();
    stop_ = false;
    hurry_ = false;
    result_.reset();
    error_ = nullptr;
    scenario_ = std::move(s);
    py::gil_scoped_release release;
    thread_ = std::thread([this, channel = channel_] {
      experiments::EpisodeOptions options;
      options.out_dir = out_dir_;
      options.models = &registry_;
      options.stop = &stop_;
      options.hurry = &hurry_;
      options.write_report = report_;
      options.coverage_probe = [channel](std::function<double(const cera::OccupancyGrid&)> probe) {
        const std::lock_guard lock(channel->mutex);
        channel->coverage_of = std::move(probe);
      };
      try {
        result_ = experiments::run_episode(*scenario_, options);
      } catch (...) {
        error_ = std::current_exception();
      }
      const std::lock_guard lock(channel->mutex);
      channel->finished = true;
      channel->changed.notify_all();
    });
  }

  // (obs or None, coverage, status or None, out_dir): waits for the episode's next core step.
  py::tuple next() {
    std::optional<py::error_already_set> interrupt;
    wait_watching_signals(
        [&](auto timeout) {
          std::unique_lock lock(channel_->mutex);
          return channel_->changed.wait_for(lock, timeout, [&] { return channel_->input || channel_->finished; });
        },
        stop_, hurry_, interrupt);
    if (interrupt) {  // the episode stops at its next cycle; its folder is written
      close();
      throw std::move(*interrupt);
    }
    std::unique_lock lock(channel_->mutex);
    if (channel_->input) return py::make_tuple((*view_)(*channel_->input), channel_->coverage, py::none(), out_dir_.string());
    lock.unlock();
    return ended();
  }

  py::tuple first() {
    if (!thread_.joinable()) throw std::logic_error("cera.Env: reset() first");
    return next();
  }

  py::tuple step(py::handle commands) {
    if (!thread_.joinable() || !channel_) throw std::logic_error("cera.Env: reset() first");
    {
      const std::lock_guard lock(channel_->mutex);
      if (channel_->finished) throw std::logic_error("cera.Env: the episode has ended; reset() starts another");
    }
    cera::CoreCommands c = cera_python::commands_of(commands);  // a TypeError before anything moves
    {
      const std::lock_guard lock(channel_->mutex);
      channel_->commands = std::move(c);
      channel_->input = nullptr;  // answered: next() waits for the next step's input
      channel_->changed.notify_all();
    }
    return next();
  }

  // Ends the running episode (it stops at its next cycle and writes its folder) and waits for it.
  void close() {
    if (!thread_.joinable()) return;
    stop_ = true;
    {
      const std::lock_guard lock(channel_->mutex);
      channel_->closing = true;
      channel_->changed.notify_all();
    }
    {
      py::gil_scoped_release release;
      thread_.join();
    }
    view_.reset();
  }

 private:
  experiments::Scenario scenario_for(std::optional<std::uint64_t> seed) {
    Settings settings = settings_;
    if (seed) settings.emplace_back("run.seed", std::to_string(*seed));
    experiments::Scenario s = scenario_of(path_or_xml_, settings, registry_);
    if (s.mode != robots::LoopMode::lockstep) {
      throw experiments::ScenarioError("cera.Env: run.mode: expected lockstep (an episode stepped from Python waits "
                                       "for each step), got " + std::string(experiments::to_string(s.mode)));
    }
    s.model = kEnvModel;   // the scenario's own model is replaced, with its parameters
    s.model_params.clear();
    s.watchdog_ms = 0;     // the episode waits on Python as long as Python takes
    return s;
  }

  py::tuple ended() {
    {
      py::gil_scoped_release release;
      if (thread_.joinable()) thread_.join();
    }
    view_.reset();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return py::make_tuple(py::none(), 0.0, result_ ? py::object(py::str(experiments::to_string(result_->status))) : py::none(),
                          out_dir_.string());
  }

  std::string path_or_xml_;
  Settings settings_;
  bool report_;
  cera::ModelRegistry registry_;
  std::optional<experiments::Scenario> scenario_;
  std::filesystem::path out_dir_;
  std::shared_ptr<Channel> channel_;
  std::unique_ptr<cera_python::InputView> view_;
  std::atomic<bool> stop_{false}, hurry_{false};
  std::optional<experiments::EpisodeResult> result_;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace
}  // namespace cera_python

PYBIND11_MODULE(_cera, m) {
  m.doc() = "CERA-CRANIUM episodes (the C++ side of the cera package)";
  py::register_exception<experiments::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<experiments::OutputError>(m, "OutputError", PyExc_OSError);
  cera_python::add_python_family(false);
  m.def("run_episode", &cera_python::run_episode, py::arg("scenario"), py::arg("settings"), py::arg("out_dir"),
        py::arg("model") = py::none(), py::arg("report") = true,
        "Runs one episode; returns (status, out_dir). Raises ScenarioError for bad input.");
  py::class_<cera_python::Env>(m, "Env")
      .def(py::init<std::string, cera_python::Settings, bool>(), py::arg("scenario"), py::arg("settings"),
           py::arg("report") = true)
      .def("reset", &cera_python::Env::reset, py::arg("seed"), py::arg("out_dir"))
      .def("first", &cera_python::Env::first)
      .def("step", &cera_python::Env::step, py::arg("commands"))
      .def("close", &cera_python::Env::close);
  m.def("default_scenario_path", [] { return experiments::default_scenario_path().string(); });

  // An episode's trace through its index, a frame at a time (Episode.trace in __init__.py).
  py::register_exception<tracing::TraceError>(m, "TraceError", PyExc_ValueError);
  py::class_<tracing::TraceReader>(m, "TraceReader")
      .def(py::init<const std::filesystem::path&>(), py::arg("out_dir"))
      .def("frames", [](const tracing::TraceReader& r) { return r.index().frames.size(); })
      .def("frame", [](const tracing::TraceReader& r, std::size_t i) {
        if (i >= r.index().frames.size()) throw py::index_error("trace frame " + std::to_string(i) + " out of range");
        return py::bytes(*r.frame(i));  // checked against the index
      });
}
