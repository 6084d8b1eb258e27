// The built-in cognitive models. Adding a model: one class in one file under models/ that
// defines `std::unique_ptr<CognitiveModel> make_<name>_model(ModelContext&)`, plus one line in
// CERA_BUILTIN_MODELS below.
#include <algorithm>
#include <stdexcept>

#include "cera/cognitive_model.hpp"

#define CERA_BUILTIN_MODELS(X)                                                                  \
  X(null, "no modulation: the robot runs on reflexes and mission behaviors alone")             \
  X(curiosity, "rule-based emotions (curiosity, fear, boredom) direct attention (paper 3.2)")  \
  X(random, "random attention: a random nearby focus every few seconds")                       \
  X(frontier, "not a consciousness model: classical nearest-frontier exploration (Yamauchi 1997)")

namespace cera {

#define CERA_DECLARE_MODEL(name, description) std::unique_ptr<CognitiveModel> make_##name##_model(ModelContext&);
CERA_BUILTIN_MODELS(CERA_DECLARE_MODEL)
#undef CERA_DECLARE_MODEL

const ModelRegistry& ModelRegistry::builtin() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
#define CERA_ADD_MODEL(name, description) r.add(#name, description, make_##name##_model);
    CERA_BUILTIN_MODELS(CERA_ADD_MODEL)
#undef CERA_ADD_MODEL
    return r;
  }();
  return registry;
}

void ModelRegistry::add(std::string name, std::string description, ModelFactory factory) {
  if (find(name)) throw std::invalid_argument("cognitive model '" + name + "' is registered twice");
  models_.push_back({std::move(name), std::move(description), std::move(factory)});
}

const ModelInfo* ModelRegistry::find(std::string_view name) const {
  for (const ModelInfo& m : models_) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::vector<const ModelInfo*> ModelRegistry::list() const {
  std::vector<const ModelInfo*> out;
  for (const ModelInfo& m : models_) out.push_back(&m);
  std::sort(out.begin(), out.end(), [](const ModelInfo* a, const ModelInfo* b) { return a->name < b->name; });
  return out;
}

std::unique_ptr<CognitiveModel> ModelRegistry::create(std::string_view name, ModelParams& params,
                                                      cranium::Random random) const {
  const ModelInfo* info = find(name);
  if (!info) {
    std::string known;
    for (const ModelInfo* m : list()) known += (known.empty() ? "" : ", ") + m->name;
    throw std::invalid_argument("unknown cognitive model '" + std::string(name) + "' (known: " + known + ")");
  }
  ModelContext ctx{params, std::move(random)};
  std::unique_ptr<CognitiveModel> model = info->factory(ctx);
  const std::vector<std::string> unread = params.unread();
  if (!unread.empty()) {
    std::string names;
    for (const std::string& n : unread) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("cognitive model '" + std::string(name) + "' has no parameter " + names);
  }
  return model;
}

}  // namespace cera
