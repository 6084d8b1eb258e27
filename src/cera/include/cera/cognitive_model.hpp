#pragma once
// The CERA core layer's pluggable machine-consciousness cognitive model (paper 3.2, figure 14).
//
// A model sees only what reaches the core layer: the explicit content (the mission workspace's
// winning mission and complex percepts, with their CJ-indexes), the match/mismatch/novelty
// signals among them, the mission's goal accomplishment and the behaviors being executed. It
// answers with context commands (a contextual J-index: where attention points) and workspace
// parameter commands. Agent, mission and environment stay fixed; only the model changes.
//
// A new model is one file under src/cera/core/models/ holding its class, in a namespace of its
// own, and its registration: `const RegisterModel<MyModel> registered{"name", "description"};`.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <source_location>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cera/behaviors.hpp"
#include "cera/geometry.hpp"
#include "cera/mission_percepts.hpp"
#include "cranium/item.hpp"
#include "cranium/random.hpp"
#include "cranium/workspace.hpp"

namespace cera {

struct CoreInput {
  cranium::TimeMs now_ms = 0;
  Pose2 pose;                                   // the robot's own (odometry) estimate
  std::vector<cranium::ItemView> explicit_content;  // this cycle's winners, highest first
  std::vector<cranium::ItemView> signals;           // mismatch/novelty items among new winners
  std::vector<cranium::ItemView> behaviors;         // mission and simple behaviors in progress
  std::vector<cranium::ItemView> goal_reports;      // mission status items since the last cycle
  std::shared_ptr<const MapPercept> map;            // the latest map mission percept
};

// Where attention points: a contextual J-index in the odometry frame. The core layer turns it
// into a context command for each workspace (in that workspace's frame).
struct Attention {
  OdometryPoint target;
  double location_weight = 1.0;
  double time_weight = 0.0;
  double kernel_scale_m = 2.0;                  // relevance halves at this distance (inverse kernel)
  std::string reason;                           // which rule produced it (traced)
};

struct CoreCommands {
  std::optional<Attention> attention;                   // empty: keep the current context
  std::optional<cranium::ParameterCommand> physical;    // workspace parameter commands
  std::optional<cranium::ParameterCommand> mission;
};

class CognitiveModel {
 public:
  virtual ~CognitiveModel() = default;
  virtual CoreCommands step(const CoreInput& input) = 0;
  // The model's internal state for traces and video (e.g. emotions), as name/value pairs.
  virtual std::vector<std::pair<std::string, double>> state() const { return {}; }
};

// Model parameters from a scenario file. A model reads each parameter it knows with get();
// the factory then rejects whatever it did not read (unknown parameters are errors).
class ModelParams {
 public:
  ModelParams() = default;
  explicit ModelParams(std::map<std::string, double> values) : values_(std::move(values)) {}
  double get(const std::string& name, double default_value);
  // Names that were given but never read.
  std::vector<std::string> unread() const;
  const std::map<std::string, double>& values() const { return values_; }
  // Every parameter read so far with the value get() returned (given or default): what the
  // model runs with, for a resolved scenario file.
  const std::map<std::string, double>& used() const { return used_; }

 private:
  std::map<std::string, double> values_;
  std::map<std::string, bool> read_;
  std::map<std::string, double> used_;
};

struct ModelContext {
  ModelParams& params;
  cranium::Random random;                       // the model's own stream of the episode's generator
};

using ModelFactory = std::function<std::unique_ptr<CognitiveModel>(ModelContext&)>;

struct ModelInfo {
  std::string name;
  std::string description;
  ModelFactory factory;
  std::string source_file;                      // where a built-in model registered itself
};

// A family of models named by a prefix and built from the rest of their name when first asked
// for: the Python models, "python:FILE:CLASS" (python/src/python_models.hpp). Returns the
// model's info, or throws std::invalid_argument with a one-line reason naming what is wrong
// (the file, the class).
using ModelResolver = std::function<ModelInfo(std::string_view name)>;
// A family member's name with the file it names made absolute against `base` (a scenario's
// folder, or the current one for --model), so that it means the same file from anywhere.
using ModelRebaser = std::function<std::string(std::string_view name, const std::string& base)>;

class ModelRegistry {
 public:
  // The registry with every built-in model: those whose files registered themselves, and the
  // families added with add_builtin_family().
  static const ModelRegistry& builtin();
  // Adds a family to the built-in registry; for a program's start, before any thread asks it.
  static void add_builtin_family(std::string prefix, std::string description, ModelResolver resolve,
                                 ModelRebaser rebase = nullptr);

  // Throws std::invalid_argument for a name already registered (naming both files).
  void add(std::string name, std::string description, ModelFactory factory, std::string source_file = {});
  template <class Model>
  void add(std::string name, std::string description) {
    add(std::move(name), std::move(description),
        [](ModelContext& ctx) { return std::make_unique<Model>(ctx); });
  }

  void add_family(std::string prefix, std::string description, ModelResolver resolve, ModelRebaser rebase = nullptr);
  // The name as its family rebases it against `base` (the name itself for a built-in model).
  std::string rebased(std::string_view name, const std::string& base) const;

  // A model's info by its name; a family's member is resolved on first use (once per name,
  // also when two threads ask at once; a copy of the registry shares what was resolved). Nothing
  // for an unknown name; a family's reason for a name it cannot resolve is thrown
  // (std::invalid_argument).
  const ModelInfo* find(std::string_view name) const;
  std::vector<const ModelInfo*> list() const;  // sorted by name (not families' members)
  struct Family {
    std::string prefix;
    std::string description;  // `cera models` prints it as the family's line
    ModelResolver resolve;
    ModelRebaser rebase;
  };
  const std::vector<Family>& families() const { return families_; }
  // Builds a model; throws std::invalid_argument naming an unknown model (and the known ones)
  // or a parameter the model does not read.
  std::unique_ptr<CognitiveModel> create(std::string_view name, ModelParams& params,
                                         cranium::Random random) const;

 private:
  template <class Model>
  friend class RegisterModel;
  static ModelRegistry& builtin_for_registration();

  std::vector<ModelInfo> models_;
  std::vector<Family> families_;
  struct Resolved {
    std::mutex mutex;
    std::map<std::string, std::unique_ptr<ModelInfo>, std::less<>> models;
  };
  std::shared_ptr<Resolved> resolved_ = std::make_shared<Resolved>();
};

// A built-in model's registration, at namespace scope in the model's own file:
//   const RegisterModel<WanderlustModel> registered{"wanderlust", "attends to the first novelty"};
// It runs while the program starts. The models' library is linked whole into every program
// (src/cera/CMakeLists.txt), since nothing else refers to a model file and a static library's
// unreferenced files are otherwise dropped by the linker.
template <class Model>
class RegisterModel {
 public:
  RegisterModel(std::string name, std::string description,
                std::source_location where = std::source_location::current()) {
    ModelRegistry::builtin_for_registration().add(
        std::move(name), std::move(description), [](ModelContext& ctx) { return std::make_unique<Model>(ctx); },
        where.file_name());
  }
};

}  // namespace cera
