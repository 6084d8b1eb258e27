#pragma once
// Cognitive models written in Python (issue 18, item 3): a subclass of cera.CognitiveModel
// (python/cera/model.py) runs in the core layer as a C++ model does. The library is linked into
// the extension cera._cera (cera.run(..., model=Class), cera.Env) and into the `cera` program,
// which embeds the interpreter on first use (`--model python:FILE.py:CLASS`).
//
// The view: each core step, the CoreInput becomes a cera.CoreInput of plain Python objects
// (model.py's classes: items with their J-indexes, typed payloads, points typed by frame, the
// map as a read-only numpy array over the grid's own cells, shared until the map changes);
// the answer, a cera.CoreCommands, is checked (an Attention's target must be an OdometryPoint)
// and turned back. No pybind11 class is registered: the program and the extension, both in one
// process when a model file imports cera, share nothing but the interpreter.
//
// Threads: the core layer calls step() on the CERA thread, which takes the GIL for the step
// (pybind11::gil_scoped_acquire) and lets it go after; state() is the state the model reported
// after its last step, kept in C++, so the video's snapshot and the trace need no GIL. The
// episode's hang watchdog needs no GIL either: a model that blocks, holding the GIL or not,
// ends as model_hung.
//
// Errors: an exception from step() or state() ends the episode as model_error, the message
// the traceback's last line ("python model FILE:CLASS: ZeroDivisionError: division by zero"),
// the whole traceback on sys.stderr (the sweep's cera.log). One from the constructor, or a file
// that cannot be loaded, is bad input: std::invalid_argument with one line naming the file.
#include <memory>
#include <string>
#include <string_view>

#include <pybind11/pybind11.h>

#include "cera/cognitive_model.hpp"

namespace cera_python {

namespace py = pybind11;

inline constexpr std::string_view kPythonPrefix = "python:";

// Adds the family "python:FILE:CLASS" to the built-in registry. `embed`: a program without an
// interpreter of its own (the CLI), which starts one the first time a Python model is named
// (finish_embedded() ends it). The extension passes false: Python runs it.
void add_python_family(bool embed);
// Ends the interpreter the program started, if it did; a no-op otherwise.
void finish_embedded();

// "python:FILE:CLASS" with FILE made absolute against `base` (nothing else changes); other
// names are returned as they are.
std::string absolute_model_name(std::string_view name, const std::string& base);

// How messages name a Python model: "python:/x/wanderlust.py:Wanderlust" -> "wanderlust.py:Wanderlust".
std::string model_label_of(std::string_view name);

// A model factory for a Python class (cera.run(..., model=Class)); the GIL must be held.
cera::ModelFactory factory_of(py::object cls, std::string label);

// cera.CoreInput for a C++ one (GIL held). Keeps the last map's Python object: a step whose
// map is the same grid gets the same object.
class InputView {
 public:
  InputView();
  ~InputView();
  InputView(const InputView&) = delete;
  InputView& operator=(const InputView&) = delete;
  py::object operator()(const cera::CoreInput& in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// cera.CoreCommands (or anything else) to the C++ commands; throws py::type_error or
// py::value_error naming what is wrong. GIL held.
cera::CoreCommands commands_of(py::handle out);

// The traceback's last line, with the whole traceback written to sys.stderr under `header`.
// GIL held; clears nothing (the error_already_set keeps the error).
std::string report_python_error(py::error_already_set& e, const std::string& header);

}  // namespace cera_python
