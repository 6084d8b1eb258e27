// cera._cera, the Python package's extension: an episode run from Python as `cera run` runs it
// (python/cera/__init__.py wraps it). The episode runs on a thread of its own, without the GIL,
// while the calling thread watches for Python's signals: Ctrl-C stops the episode at its next
// cycle (status interrupted, its data kept), a second one drops the video, and the
// KeyboardInterrupt is raised once the folder is written.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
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
#include "tracing/trace_reader.hpp"

namespace py = pybind11;

namespace cera_python {
namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;

// A scenario given as XML text starts with '<'; anything else is a file's path. Relative paths
// (the file, and paths inside XML text) resolve against the current folder, as for `cera run`.
experiments::Scenario scenario_of(const std::string& path_or_xml, const Settings& settings) {
  const std::size_t first = path_or_xml.find_first_not_of(" \t\r\n");
  const std::filesystem::path cwd = std::filesystem::current_path();
  experiments::Scenario s =
      first != std::string::npos && path_or_xml[first] == '<'
          ? experiments::parse_scenario(path_or_xml, "<scenario text>", cwd)
          : experiments::load_scenario(path_or_xml.empty() ? experiments::default_scenario_path()
                                                           : std::filesystem::path(path_or_xml));
  for (const auto& [path, value] : settings) experiments::set_parameter(s, path, value, "cera.run(" + path + ")", cwd);
  return s;
}

// Returns (status, out_dir); the caller reads metrics.json from out_dir.
py::tuple run_episode(const std::string& path_or_xml, const Settings& settings, const std::string& out_dir) {
  const experiments::Scenario scenario = scenario_of(path_or_xml, settings);
  experiments::EpisodeOptions options;
  options.out_dir = out_dir.empty() ? experiments::default_out_dir(scenario) : std::filesystem::path(out_dir);
  std::atomic<bool> stop{false}, hurry{false};
  options.stop = &stop;
  options.hurry = &hurry;

  std::future<experiments::EpisodeResult> episode =
      std::async(std::launch::async, [&] { return experiments::run_episode(scenario, options); });
  std::optional<py::error_already_set> interrupt;  // the first signal's exception, raised at the end
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release release;
      done = episode.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready;
    }
    if (done) break;
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set e;  // takes Python's error indicator
      if (stop.exchange(true)) hurry = true;
      if (!interrupt) interrupt.emplace(std::move(e));
    }
  }
  const experiments::EpisodeResult r = episode.get();  // rethrows the episode's exception
  if (interrupt) throw std::move(*interrupt);
  return py::make_tuple(experiments::to_string(r.status), r.out_dir.string());
}

}  // namespace
}  // namespace cera_python

PYBIND11_MODULE(_cera, m) {
  m.doc() = "CERA-CRANIUM episodes (the C++ side of the cera package)";
  py::register_exception<experiments::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<experiments::OutputError>(m, "OutputError", PyExc_OSError);
  m.def("run_episode", &cera_python::run_episode, py::arg("scenario"), py::arg("settings"), py::arg("out_dir"),
        "Runs one episode; returns (status, out_dir). Raises ScenarioError for bad input.");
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
