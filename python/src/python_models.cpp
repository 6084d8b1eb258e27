// Cognitive models in Python (python_models.hpp).
#include "python_models.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cera/behaviors.hpp"
#include "cera/mission_percepts.hpp"
#include "cera/percepts.hpp"
#include "cranium/json_writer.hpp"

namespace cera_python {

namespace {

using cranium::ContentItem;

// --- the interpreter of a program that embeds one ------------------------------------------------

bool embed_wanted = false;
PyThreadState* embedded_main = nullptr;  // the program's main thread state while the GIL is let go
std::once_flag embedded_once;

// Starts the interpreter (on the thread that first names a Python model: the program's main
// thread, parsing its scenario) and lets go of the GIL, so that whichever thread runs the core
// layer can take it. Python installs no signal handler: the program's own stay.
void ensure_interpreter() {
  if (!embed_wanted || Py_IsInitialized()) return;
  std::call_once(embedded_once, [] {
    // configured as python3 is (PYTHONPATH and the like count), but for two things: Python
    // installs no signal handler, and str hashes are fixed unless PYTHONHASHSEED chooses, so
    // that a model iterating a set of names does so in the same order in every episode and a
    // lockstep episode stays a pure function of its scenario and seed
    PyConfig config;
    PyConfig_InitPythonConfig(&config);
    config.install_signal_handlers = 0;
    config.parse_argv = 0;
    const char* hash_seed = std::getenv("PYTHONHASHSEED");
    if (hash_seed == nullptr || *hash_seed == '\0') {
      config.use_hash_seed = 1;
      config.hash_seed = 0;
    }
    py::initialize_interpreter(&config, 0, nullptr, false);
    {
      py::list path = py::module_::import("sys").attr("path");
      path.insert(0, CERA_PYTHON_PACKAGE_PARENT);  // where the build assembles the cera package
    }
    embedded_main = PyEval_SaveThread();
  });
}

// --- small conversions ------------------------------------------------------------------------

double finite_number(py::handle value, const char* what) {
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)) {
    throw py::type_error(std::string(what) + ": expected a number, got " + std::string(py::str(value.get_type().attr("__name__"))));
  }
  const double d = value.cast<double>();
  if (!std::isfinite(d)) throw py::value_error(std::string(what) + ": expected a finite number, got " + std::to_string(d));
  return d;
}

std::string type_name(py::handle value) { return py::str(value.get_type().attr("__name__")); }

struct Classes {
  py::module_ m = py::module_::import("cera.model");
  py::object Item = m.attr("Item"), JIndex = m.attr("JIndex"), Pose2 = m.attr("Pose2");
  py::object RobotPoint = m.attr("RobotPoint"), OdometryPoint = m.attr("OdometryPoint");
  py::object NoveltyPercept = m.attr("NoveltyPercept"), WallPercept = m.attr("WallPercept"),
             CorridorPercept = m.attr("CorridorPercept"), NearestObstacle = m.attr("NearestObstacle"),
             PossibleImpact = m.attr("PossibleImpact"), MismatchPercept = m.attr("MismatchPercept"),
             BumperComplexPercept = m.attr("BumperComplexPercept"),
             ObstacleComplexPercept = m.attr("ObstacleComplexPercept"), SonarScanPercept = m.attr("SonarScanPercept"),
             BodyState = m.attr("BodyState"), MissionBehavior = m.attr("MissionBehavior"),
             SimpleBehavior = m.attr("SimpleBehavior"), BehaviorStatus = m.attr("BehaviorStatus"),
             MissionStatus = m.attr("MissionStatus"), MapPercept = m.attr("MapPercept"), Map = m.attr("Map"),
             OtherPayload = m.attr("OtherPayload"), CoreInput = m.attr("CoreInput");
  py::object CoreCommands = m.attr("CoreCommands"), Attention = m.attr("Attention"),
             ParameterCommand = m.attr("ParameterCommand"), CognitiveModel = m.attr("CognitiveModel");
  py::object ModelParams = m.attr("ModelParams"), Random = m.attr("Random"), ModelContext = m.attr("ModelContext");
  py::object json_loads = py::module_::import("json").attr("loads");
  py::object infinity = py::float_(INFINITY);
};

py::str text(std::string_view s) { return py::str(s.data(), s.size()); }

// --- the view: CoreInput to Python ---------------------------------------------------------------

class Converter {
 public:
  explicit Converter(const Classes& c) : c_(c) {}

  py::object pose(const cera::Pose2& p) const { return c_.Pose2(p.x, p.y, p.theta); }
  py::object robot_point(const cera::RobotPoint& p) const { return c_.RobotPoint(p.x(), p.y()); }
  py::object odometry_point(const cera::OdometryPoint& p) const { return c_.OdometryPoint(p.x(), p.y()); }

  py::object index(const cranium::ContextIndex& index) const {
    py::tuple referents(index.referents().size());
    for (std::size_t i = 0; i < index.referents().size(); ++i) {
      const cranium::Referent& r = index.referents()[i];
      referents[i] = py::make_tuple(r.x, r.y, r.z);
    }
    py::dict dims;
    for (std::size_t i = 0; i < index.dimension_count(); ++i) {
      const auto [dim, value] = index.dimension(i);
      dims[text(dim.name())] = value;
    }
    const std::optional<cranium::TimeMs> t = index.time();
    return c_.JIndex(referents, t ? py::object(py::int_(*t)) : py::none(), dims);
  }

  py::object payload(const ContentItem& item) const {
    using namespace cera;
    if (item.is<NoveltyPercept>()) {
      const auto& p = item.as<NoveltyPercept>();
      return c_.NoveltyPercept(odometry_point(p.target), p.bearing, p.path_distance_m, p.unknown_cells,
                               odometry_point(p.robot));
    }
    if (item.is<MismatchPercept>()) {
      const auto& p = item.as<MismatchPercept>();
      return c_.MismatchPercept(p.transducer, p.predicted_m, p.measured_m, pose(p.sensed_from));
    }
    if (item.is<WallPercept>()) {
      const auto& p = item.as<WallPercept>();
      return c_.WallPercept(odometry_point(p.a), odometry_point(p.b), p.support);
    }
    if (item.is<CorridorPercept>()) {
      const auto& p = item.as<CorridorPercept>();
      return c_.CorridorPercept(odometry_point(p.axis_a), odometry_point(p.axis_b), p.width_m);
    }
    if (item.is<NearestObstacle>()) {
      const auto& p = item.as<NearestObstacle>();
      return c_.NearestObstacle(robot_point(p.point), p.distance_m, p.bearing, pose(p.sensed_from));
    }
    if (item.is<PossibleImpact>()) {
      const auto& p = item.as<PossibleImpact>();
      return c_.PossibleImpact(robot_point(p.point), p.distance_m, p.time_to_impact_s, p.approaching, pose(p.sensed_from));
    }
    if (item.is<BumperComplexPercept>()) {
      const auto& p = item.as<BumperComplexPercept>();
      return c_.BumperComplexPercept(py::tuple(py::cast(p.panels)), p.front, p.left_angle, p.right_angle,
                                     pose(p.sensed_from));
    }
    if (item.is<ObstacleComplexPercept>()) {
      const auto& p = item.as<ObstacleComplexPercept>();
      py::tuple points(p.points.size());
      for (std::size_t i = 0; i < p.points.size(); ++i) points[i] = robot_point(p.points[i]);
      return c_.ObstacleComplexPercept(points, py::tuple(py::cast(p.transducers)), p.nearest_m, pose(p.sensed_from));
    }
    if (item.is<SonarScanPercept>()) {
      const auto& p = item.as<SonarScanPercept>();
      py::tuple ranges(p.readings.size());
      for (std::size_t i = 0; i < p.readings.size(); ++i) ranges[i] = py::float_(p.readings[i].range_m);
      return c_.SonarScanPercept(ranges, pose(p.sensed_from), p.scan);
    }
    if (item.is<BodyState>()) {
      const auto& p = item.as<BodyState>();
      return c_.BodyState(pose(p.pose), p.v, p.w, p.time_ms);
    }
    if (item.is<MissionBehavior>()) {
      const auto& p = item.as<MissionBehavior>();
      return c_.MissionBehavior(text(to_string(p.kind)), odometry_point(p.target), p.from_attention);
    }
    if (item.is<SimpleBehavior>()) {
      const auto& p = item.as<SimpleBehavior>();
      return c_.SimpleBehavior(text(to_string(p.kind)), text(to_string(p.priority)), odometry_point(p.target), p.speed,
                               p.back_off_m, p.turn_rad, p.mission_behavior, p.stimulus_ms, pose(p.planned_from));
    }
    if (item.is<BehaviorStatus>()) {
      const auto& p = item.as<BehaviorStatus>();
      return c_.BehaviorStatus(p.behavior, p.mission_behavior, text(to_string(p.kind)), text(to_string(p.outcome)),
                               pose(p.planned_from));
    }
    if (item.is<MissionStatus>()) {
      const auto& p = item.as<MissionStatus>();
      return c_.MissionStatus(p.mission_behavior, text(to_string(p.outcome)), odometry_point(p.target), p.known_area_m2);
    }
    // any other type: the fields it traces
    cranium::JsonWriter w;
    w.begin_object();
    item.payload->describe(w);
    w.end_object();
    return c_.OtherPayload(c_.json_loads(w.str()));
  }

  // What an item shows that never changes (items are immutable once committed).
  struct Fixed {
    py::object type, signal, producer, provenance, index, payload;
  };
  Fixed fixed(const ContentItem& i) const {
    py::tuple provenance(i.provenance.size());
    for (std::size_t k = 0; k < i.provenance.size(); ++k) provenance[k] = py::int_(i.provenance[k]);
    return {text(i.type->name), text(cranium::to_string(i.signal)), text(i.producer), provenance, index(i.index),
            payload(i)};
  }
  py::object item(const cranium::ItemView& v, const Fixed& f) const {
    const ContentItem& i = *v.item;
    return c_.Item(i.id, f.type, f.signal, v.activation, i.salience, i.created_ms, i.expires_ms, f.producer,
                   f.provenance, f.index, f.payload);
  }

 private:
  const Classes& c_;
};

// --- the commands: Python to C++ ---------------------------------------------------------------

std::optional<cranium::ParameterCommand> parameter_command(const Classes& c, py::handle p, const char* which) {
  if (p.is_none()) return std::nullopt;
  if (!py::isinstance(p, c.ParameterCommand)) {
    throw py::type_error(std::string("CoreCommands.") + which + ": expected a cera.ParameterCommand or None, got " +
                         type_name(p));
  }
  cranium::ParameterCommand out;
  const auto number = [&](const char* name, std::optional<double>& field) {
    py::object v = p.attr(name);
    if (!v.is_none()) field = finite_number(v, (std::string(which) + "." + name).c_str());
  };
  const auto count = [&](const char* name, auto& field, long long lowest) {
    py::object v = p.attr(name);
    if (v.is_none()) return;
    const std::string what = std::string(which) + "." + name;
    if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) throw py::type_error(what + ": expected an int, got " + type_name(v));
    const long long n = v.cast<long long>();
    if (n < lowest) throw py::value_error(what + ": expected at least " + std::to_string(lowest) + ", got " + std::to_string(n));
    field = static_cast<std::remove_reference_t<decltype(*field)>>(n);
  };
  number("item_threshold", out.item_threshold);
  number("processor_threshold", out.processor_threshold);
  number("decay_rate_per_s", out.decay_rate_per_s);
  count("capacity", out.capacity, 1);
  count("winners_per_cycle", out.winners_per_cycle, 1);
  count("item_ttl_ms", out.item_ttl_ms, 1);
  return out;
}

cera::CoreCommands commands_with(const Classes& c, py::handle out) {
  if (!py::isinstance(out, c.CoreCommands)) {
    throw py::type_error("step() returned " + type_name(out) + ", expected a cera.CoreCommands");
  }
  cera::CoreCommands commands;
  py::object a = out.attr("attention");
  if (!a.is_none()) {
    if (!py::isinstance(a, c.Attention)) throw py::type_error("CoreCommands.attention: expected a cera.Attention or None, got " + type_name(a));
    py::object target = a.attr("target");
    if (!py::isinstance(target, c.OdometryPoint)) {
      throw py::type_error("Attention.target: expected a cera.OdometryPoint (the core layer's frame), got " + type_name(target));
    }
    cera::Attention attention;
    attention.target = cera::OdometryPoint(finite_number(target.attr("x"), "Attention.target.x"),
                                           finite_number(target.attr("y"), "Attention.target.y"));
    attention.location_weight = finite_number(a.attr("location_weight"), "Attention.location_weight");
    attention.time_weight = finite_number(a.attr("time_weight"), "Attention.time_weight");
    attention.kernel_scale_m = finite_number(a.attr("kernel_scale_m"), "Attention.kernel_scale_m");
    if (attention.kernel_scale_m <= 0) throw py::value_error("Attention.kernel_scale_m: expected a number > 0");
    py::object reason = a.attr("reason");
    if (!py::isinstance<py::str>(reason)) throw py::type_error("Attention.reason: expected a str, got " + type_name(reason));
    attention.reason = reason.cast<std::string>();
    commands.attention = std::move(attention);
  }
  commands.physical = parameter_command(c, out.attr("physical"), "physical");
  commands.mission = parameter_command(c, out.attr("mission"), "mission");
  return commands;
}

std::vector<std::pair<std::string, double>> state_of(py::handle state) {
  std::vector<std::pair<std::string, double>> out;
  if (state.is_none()) return out;
  py::object items = py::isinstance<py::dict>(state) ? py::reinterpret_borrow<py::object>(state).attr("items")()
                                                      : py::reinterpret_borrow<py::object>(state);
  for (py::handle pair : items) {
    py::tuple t = py::reinterpret_borrow<py::object>(pair).cast<py::tuple>();
    if (t.size() != 2 || !py::isinstance<py::str>(t[0])) throw py::type_error("state(): expected {name: number} or (name, number) pairs");
    const std::string name = t[0].cast<std::string>();
    out.emplace_back(name, finite_number(t[1], ("state()[" + name + "]").c_str()));
  }
  return out;
}

// --- a Python model in the core layer ----------------------------------------------------------

class PythonModel final : public cera::CognitiveModel {
 public:
  // GIL held. The view is made here, so that the first step (timed by the hang watchdog) does
  // not pay for its imports.
  PythonModel(py::object instance, std::string label)
      : label_(std::move(label)), instance_(std::move(instance)), step_(instance_.attr("step")),
        state_(instance_.attr("state")), classes_(std::make_unique<Classes>()), view_(std::make_unique<InputView>()) {}

  ~PythonModel() override {
    py::gil_scoped_acquire gil;
    step_ = py::object();
    state_ = py::object();
    instance_ = py::object();
    classes_.reset();
    view_.reset();
  }

  cera::CoreCommands step(const cera::CoreInput& in) override {
    py::gil_scoped_acquire gil;
    try {
      py::object out = step_((*view_)(in));
      cera::CoreCommands commands = commands_with(*classes_, out);
      state_cache_ = state_of(state_());
      return commands;
    } catch (py::error_already_set& e) {
      const std::string last = report_python_error(
          e, "cera: the Python model " + label_ + " raised at t = " + std::to_string(in.now_ms / 1000.0) + " s:");
      throw std::runtime_error("python model " + label_ + ": " + last);
    } catch (const std::exception& e) {  // a conversion's own error (py::type_error and the like)
      throw std::runtime_error("python model " + label_ + ": " + e.what());
    }
  }

  // What the model reported after its last step (python_models.hpp: no GIL here).
  std::vector<std::pair<std::string, double>> state() const override { return state_cache_; }

 private:
  std::string label_;
  py::object instance_, step_, state_;
  std::unique_ptr<Classes> classes_;
  std::unique_ptr<InputView> view_;
  std::vector<std::pair<std::string, double>> state_cache_;
};

// The model's context: its parameters (read back into the C++ ModelParams once the constructor
// returned, so that unread ones are errors as for C++ models) and its own stream of the
// episode's generator.
py::object context_for(const Classes& c, cera::ModelContext& ctx) {
  auto random = std::make_shared<cranium::Random>(ctx.random);
  py::tuple functions = py::make_tuple(
      py::cpp_function([random](double lo, double hi) { return random->uniform(lo, hi); }),
      py::cpp_function([random](double mean, double sd) { return random->normal(mean, sd); }),
      py::cpp_function([random](std::uint64_t n) { return random->below(n); }),
      py::cpp_function([random] { return random->next_u64(); }));
  return c.ModelContext(c.ModelParams(ctx.params.values()), c.Random(functions, random->seed()));
}

std::unique_ptr<cera::CognitiveModel> build(py::handle cls, cera::ModelContext& ctx, const std::string& label) {
  py::gil_scoped_acquire gil;
  try {
    const Classes c;
    py::object context = context_for(c, ctx);
    py::object instance = py::reinterpret_borrow<py::object>(cls)(context);
    if (!py::isinstance(instance, c.CognitiveModel)) {
      throw std::invalid_argument("python model " + label + ": the class built a " + type_name(instance) +
                                  ", not a cera.CognitiveModel");
    }
    for (auto [name, value] : py::dict(context.attr("params").attr("_used"))) {
      ctx.params.get(name.cast<std::string>(), value.cast<double>());
    }
    return std::make_unique<PythonModel>(std::move(instance), label);
  } catch (py::error_already_set& e) {
    const std::string last = report_python_error(e, "cera: the Python model " + label + " raised in its constructor:");
    throw std::invalid_argument("python model " + label + ": its constructor raised " + last);
  }
}

// A Python object the factory keeps: let go with the GIL, or never once Python has ended.
struct PyHandle {
  PyObject* object;
  explicit PyHandle(py::object o) : object(o.release().ptr()) {}
  ~PyHandle() {
    if (!Py_IsInitialized()) return;
    py::gil_scoped_acquire gil;
    Py_DECREF(object);
  }
  PyHandle(const PyHandle&) = delete;
  PyHandle& operator=(const PyHandle&) = delete;
};

// --- python:FILE:CLASS ---------------------------------------------------------------------------

// The module in sys.modules that was loaded from `file`, or None.
py::object already_imported(const std::filesystem::path& file) {
  py::dict modules = py::module_::import("sys").attr("modules");
  std::error_code ec;
  for (auto [name, module] : py::dict(modules.attr("copy")())) {
    if (!py::hasattr(module, "__file__")) continue;
    py::object f = module.attr("__file__");
    if (!py::isinstance<py::str>(f)) continue;
    if (std::filesystem::equivalent(f.cast<std::string>(), file, ec)) return py::reinterpret_borrow<py::object>(module);
  }
  return py::none();
}

// Loads FILE (once per file: the module Python imported from it, else a module of its own,
// "cera_model_<n>") and returns CLASS from it.
py::object load_class(const std::filesystem::path& file, const std::string& class_name) {
  const std::string where = file.string();
  py::dict loaded = py::module_::import("cera.model").attr("__dict__").attr("setdefault")("_loaded_files", py::dict());
  py::object module;
  if (loaded.contains(where)) {
    module = loaded[py::str(where)];
  } else if (py::object imported = already_imported(file); !imported.is_none()) {
    module = imported;  // the module Python imported from that file: its classes are the same objects
    loaded[py::str(where)] = module;
  } else {
    py::module_ importlib_util = py::module_::import("importlib.util");
    py::module_ machinery = py::module_::import("importlib.machinery");
    const std::string name = "cera_model_" + std::to_string(py::len(loaded));
    py::object loader = machinery.attr("SourceFileLoader")(name, where);
    py::object spec = importlib_util.attr("spec_from_file_location")(name, where, py::arg("loader") = loader);
    module = importlib_util.attr("module_from_spec")(spec);
    // the file's folder on sys.path, as for a script: its neighbours import
    py::list path = py::module_::import("sys").attr("path");
    const std::string folder = file.parent_path().string();
    if (!path.contains(folder)) path.append(folder);
    py::module_::import("sys").attr("modules")[py::str(name)] = module;
    try {
      loader.attr("exec_module")(module);
    } catch (py::error_already_set& e) {
      py::module_::import("sys").attr("modules").attr("pop")(name, py::none());
      if (e.matches(PyExc_SyntaxError)) {
        py::object v = e.value();
        const py::object line = v.attr("lineno");
        const std::string msg = py::str(v.attr("msg"));
        throw std::invalid_argument(where + ":" + (line.is_none() ? std::string("1") : std::string(py::str(line))) +
                                    ": expected a Python file (SyntaxError: " + msg + ")");
      }
      if (e.matches(PyExc_ValueError) || e.matches(PyExc_UnicodeDecodeError)) {  // null bytes, not text
        throw std::invalid_argument(where + ": expected a Python file (" + std::string(py::str(e.value())) + ")");
      }
      const std::string last = report_python_error(e, "cera: importing " + where + " raised:");
      throw std::invalid_argument(where + ": importing it raised " + last);
    }
    loaded[py::str(where)] = module;
  }
  if (!py::hasattr(module, class_name.c_str())) {
    std::string classes;
    py::object model_base = py::module_::import("cera.model").attr("CognitiveModel");
    for (auto [key, value] : py::dict(module.attr("__dict__"))) {
      if (py::isinstance<py::type>(value) && PyObject_IsSubclass(value.ptr(), model_base.ptr()) == 1 &&
          !value.is(model_base)) {
        classes += (classes.empty() ? "" : ", ") + key.cast<std::string>();
      }
    }
    throw std::invalid_argument(where + ": no class '" + class_name + "' (its cera.CognitiveModel classes: " +
                                (classes.empty() ? "none" : classes) + ")");
  }
  py::object cls = module.attr(class_name.c_str());
  py::object model_base = py::module_::import("cera.model").attr("CognitiveModel");
  if (!py::isinstance<py::type>(cls) || PyObject_IsSubclass(cls.ptr(), model_base.ptr()) != 1) {
    throw std::invalid_argument(where + ": '" + class_name + "' is not a subclass of cera.CognitiveModel");
  }
  return cls;
}

// "python:FILE:CLASS" -> (FILE, CLASS); the class is after the last ':'.
std::pair<std::string, std::string> split_name(std::string_view name) {
  const std::string_view rest = name.substr(kPythonPrefix.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == rest.size()) {
    throw std::invalid_argument("expected python:FILE.py:CLASS, got '" + std::string(name) + "'");
  }
  return {std::string(rest.substr(0, colon)), std::string(rest.substr(colon + 1))};
}

cera::ModelInfo resolve(std::string_view name) {
  auto [file_text, class_name] = split_name(name);
  const std::filesystem::path file = std::filesystem::absolute(file_text);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw std::invalid_argument(file.string() + ": no such file (expected the Python file of " + std::string(name) + ")");
  }
  ensure_interpreter();
  if (!Py_IsInitialized()) throw std::invalid_argument(std::string(name) + ": this program has no Python interpreter");
  py::gil_scoped_acquire gil;
  py::object cls;
  try {
    cls = load_class(file, class_name);
  } catch (py::error_already_set& e) {  // cera.model itself did not import
    const std::string last = report_python_error(e, "cera: loading " + file.string() + " raised:");
    throw std::invalid_argument(file.string() + ": " + last);
  }
  cera::ModelInfo info;
  py::object doc = cls.attr("__doc__");
  info.description = doc.is_none() ? "a Python model"
                                    : py::str(py::str(doc).attr("strip")().attr("split")("\n")[py::int_(0)]).cast<std::string>();
  info.source_file = file.string();
  const std::string label = file.filename().string() + ":" + class_name;
  // the factory finds the class again by name (the module stays loaded): it keeps no Python
  // object past the interpreter's end
  info.factory = [file, class_name, label](cera::ModelContext& ctx) {
    py::object cls;
    {
      py::gil_scoped_acquire gil;
      cls = load_class(file, class_name);
    }
    auto model = build(cls, ctx, label);
    py::gil_scoped_acquire gil;
    cls = py::object();
    return model;
  };
  return info;
}

}  // namespace

// --- InputView ---------------------------------------------------------------------------------

struct InputView::Impl {
  Classes classes;
  Converter convert{classes};
  std::shared_ptr<const cera::OccupancyGrid> grid;  // the map last shown
  py::object map;                                    // and its Python object
  // The items of the last step and of this one, by id, converted: a winner that stays one is
  // converted once, and only its activation is new (an id names one item: the simple behavior
  // shown in the odometry frame is only ever shown so).
  std::unordered_map<cranium::ItemId, Converter::Fixed> last, current;

  py::object item(const cranium::ItemView& v) {
    auto known = current.find(v->id);
    if (known == current.end()) {
      auto before = last.find(v->id);
      known = current.emplace(v->id, before != last.end() ? std::move(before->second) : convert.fixed(*v.item)).first;
    }
    return convert.item(v, known->second);
  }
  void step_done() {
    last.swap(current);
    current.clear();
  }

  py::object map_of(const cera::MapPercept& percept) {
    if (percept.grid != grid || map.is_none()) {
      const cera::OccupancyGrid& g = *percept.grid;
      auto* keep = new std::shared_ptr<const cera::OccupancyGrid>(percept.grid);
      py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<const cera::OccupancyGrid>*>(p); });
      const auto h = static_cast<py::ssize_t>(g.height()), w = static_cast<py::ssize_t>(g.width());
      py::array_t<float> cells({h, w}, {w * static_cast<py::ssize_t>(sizeof(float)), static_cast<py::ssize_t>(sizeof(float))},
                               g.raw().data(), owner);
      cells.attr("setflags")(py::arg("write") = false);  // the grid is the agent's: read-only, never copied
      map = classes.Map(cells, g.resolution(), convert.odometry_point(cera::OdometryPoint(g.origin())), g.free_log_odds(),
                        g.occupied_log_odds(), convert.pose(percept.robot), percept.known_free_m2);
      grid = percept.grid;
    }
    return map;
  }
};

// numpy imported here, not on the first map: the first step does no import (which a model's
// hang watchdog would time, and a Ctrl-C could cut in half)
InputView::InputView() : impl_(std::make_unique<Impl>()) {
  py::module_::import("numpy");
  impl_->map = py::none();
}
InputView::~InputView() = default;

py::object InputView::operator()(const cera::CoreInput& in) {
  Impl& v = *impl_;
  // explicit content first; the signals are some of the same items, shown as the same objects
  py::list content, signals, behaviors, goals;
  for (const cranium::ItemView& item : in.explicit_content) {
    py::object o = v.item(item);
    content.append(o);
    for (const cranium::ItemView& s : in.signals) {
      if (s.item == item.item) {
        signals.append(o);
        break;
      }
    }
  }
  for (const cranium::ItemView& item : in.behaviors) behaviors.append(v.item(item));
  for (const cranium::ItemView& item : in.goal_reports) goals.append(v.item(item));
  v.step_done();
  py::object map = py::none();
  if (in.map && in.map->grid) map = v.map_of(*in.map);
  return v.classes.CoreInput(in.now_ms, v.convert.pose(in.pose), content, signals, behaviors, goals, map);
}

cera::CoreCommands commands_of(py::handle out) {
  static const Classes* classes = new Classes();  // once per process, never let go (outlives nothing)
  return commands_with(*classes, out);
}

std::string report_python_error(py::error_already_set& e, const std::string& header) {
  py::module_ traceback = py::module_::import("traceback");
  py::object sys_stderr = py::module_::import("sys").attr("stderr");
  std::string last;
  try {
    py::list lines = traceback.attr("format_exception_only")(e.type(), e.value());
    last = py::str(lines[py::len(lines) - 1]).attr("strip")().cast<std::string>();
    if (!sys_stderr.is_none()) {
      sys_stderr.attr("write")(header + "\n");
      traceback.attr("print_exception")(e.type(), e.value(), e.trace(), py::arg("file") = sys_stderr);
      sys_stderr.attr("flush")();
    }
  } catch (py::error_already_set&) {
    last = e.what();
  }
  const std::size_t newline = last.find('\n');
  if (newline != std::string::npos) last.resize(newline);
  return last;
}

void add_python_family(bool embed) {
  embed_wanted = embed;
  cera::ModelRegistry::add_builtin_family(std::string(kPythonPrefix),
                                          "python:FILE.py:CLASS  a Python model: the cera.CognitiveModel subclass CLASS in FILE.py", resolve,
                                          absolute_model_name);
}

void finish_embedded() {
  if (!embedded_main) return;
  PyEval_RestoreThread(embedded_main);
  embedded_main = nullptr;
  py::finalize_interpreter();
}

std::string absolute_model_name(std::string_view name, const std::string& base) {
  if (!name.starts_with(kPythonPrefix)) return std::string(name);
  auto [file, class_name] = split_name(name);
  return std::string(kPythonPrefix) + (std::filesystem::path(base) / file).lexically_normal().string() + ":" + class_name;
}

std::string model_label_of(std::string_view name) {
  if (name.starts_with(kPythonPrefix)) name.remove_prefix(kPythonPrefix.size());
  const std::size_t colon = name.rfind(':');
  const std::size_t slash = name.substr(0, colon == std::string_view::npos ? name.size() : colon).rfind('/');
  return std::string(slash == std::string_view::npos ? name : name.substr(slash + 1));
}

cera::ModelFactory factory_of(py::object cls, std::string label) {
  auto keep = std::make_shared<PyHandle>(std::move(cls));
  return [keep, label](cera::ModelContext& ctx) { return build(keep->object, ctx, label); };
}

}  // namespace cera_python
