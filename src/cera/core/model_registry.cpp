// The cognitive-model registry. The built-in models register themselves from their own files
// (src/cera/core/models/, a RegisterModel each) while the program starts.
#include <algorithm>
#include <stdexcept>

#include "cera/cognitive_model.hpp"

namespace cera {

// Built on first use, so a model file's registration finds it whatever the order in which the
// linker placed the files' static initializers.
ModelRegistry& ModelRegistry::builtin_for_registration() {
  static ModelRegistry registry;
  return registry;
}

const ModelRegistry& ModelRegistry::builtin() { return builtin_for_registration(); }

void ModelRegistry::add(std::string name, std::string description, ModelFactory factory, std::string source_file) {
  if (const ModelInfo* first = find(name)) {
    const std::string where = source_file.empty() ? "" : " (" + first->source_file + " and " + source_file + ")";
    throw std::invalid_argument("cognitive model '" + name + "' is registered twice" + where);
  }
  models_.push_back({std::move(name), std::move(description), std::move(factory), std::move(source_file)});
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
