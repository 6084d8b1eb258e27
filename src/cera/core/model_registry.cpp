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

void ModelRegistry::add_builtin_family(std::string prefix, std::string description, ModelResolver resolve,
                                       ModelRebaser rebase) {
  builtin_for_registration().add_family(std::move(prefix), std::move(description), std::move(resolve), std::move(rebase));
}

void ModelRegistry::add_family(std::string prefix, std::string description, ModelResolver resolve, ModelRebaser rebase) {
  if (prefix.empty()) throw std::invalid_argument("a model family needs a prefix");
  for (const Family& f : families_) {
    if (f.prefix == prefix) throw std::invalid_argument("model family '" + prefix + "' is added twice");
  }
  families_.push_back({std::move(prefix), std::move(description), std::move(resolve), std::move(rebase)});
}

std::string ModelRegistry::rebased(std::string_view name, const std::string& base) const {
  for (const ModelInfo& m : models_) {
    if (m.name == name) return m.name;
  }
  for (const Family& f : families_) {
    if (name.starts_with(f.prefix) && f.rebase) return f.rebase(name, base);
  }
  return std::string(name);
}

void ModelRegistry::add(std::string name, std::string description, ModelFactory factory, std::string source_file) {
  for (const ModelInfo& first : models_) {  // (a family's member of that name gives way to it)
    if (first.name != name) continue;
    const std::string where = source_file.empty() ? "" : " (" + first.source_file + " and " + source_file + ")";
    throw std::invalid_argument("cognitive model '" + name + "' is registered twice" + where);
  }
  models_.push_back({std::move(name), std::move(description), std::move(factory), std::move(source_file)});
}

const ModelInfo* ModelRegistry::find(std::string_view name) const {
  for (const ModelInfo& m : models_) {
    if (m.name == name) return &m;
  }
  for (const Family& f : families_) {
    if (!name.starts_with(f.prefix)) continue;
    {
      const std::lock_guard lock(resolved_->mutex);
      if (const auto it = resolved_->models.find(name); it != resolved_->models.end()) return it->second.get();
    }
    // resolved outside the lock: the Python family takes the GIL, which a thread waiting for
    // this lock may hold; two threads resolving one name at once keep the first's
    auto info = std::make_unique<ModelInfo>(f.resolve(name));
    info->name = std::string(name);
    const std::lock_guard lock(resolved_->mutex);
    return resolved_->models.emplace(std::string(name), std::move(info)).first->second.get();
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
