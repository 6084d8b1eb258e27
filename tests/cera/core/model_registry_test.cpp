// The cognitive-model registry (src/cera/core/model_registry.cpp) and the model parameters
// (model_params.cpp): every model file's self-registration reaching the program, models found
// by name, unknown names and parameters rejected with messages that say what is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "cera/cognitive_model.hpp"

namespace cera::test {
namespace {

std::string error_of(const ModelRegistry& registry, const std::string& name, ModelParams params = {}) {
  try {
    registry.create(name, params, cranium::Random(1));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The proof that no registration is lost at link time (the models' static library is linked
// whole): every file under src/cera/core/models/ registered a model in this test program.
TEST(ModelRegistry, EveryModelFileRegistersItsModel) {
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(CERA_SOURCE_DIR) /
                                                               "src/cera/core/models")) {
    if (entry.path().extension() == ".cpp") files.insert(entry.path().filename().string());
  }
  ASSERT_FALSE(files.empty());
  std::set<std::string> registered_from;
  for (const ModelInfo* m : ModelRegistry::builtin().list()) {
    registered_from.insert(std::filesystem::path(m->source_file).filename().string());
    EXPECT_FALSE(m->description.empty()) << m->name;
  }
  EXPECT_EQ(registered_from, files);
}

TEST(ModelRegistry, ListIsSortedByName) {
  std::vector<std::string> names;
  for (const ModelInfo* m : ModelRegistry::builtin().list()) names.push_back(m->name);
  ASSERT_GE(names.size(), 2u);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
}

TEST(ModelRegistry, EveryBuiltinModelIsCreatedWithItsDefaults) {
  ASSERT_FALSE(ModelRegistry::builtin().list().empty());
  for (const ModelInfo* m : ModelRegistry::builtin().list()) {
    ModelParams params;
    EXPECT_NE(ModelRegistry::builtin().create(m->name, params, cranium::Random(1)), nullptr) << m->name;
  }
}

TEST(ModelRegistry, UnknownModelIsNamedWithTheKnownOnes) {
  std::string known;
  for (const ModelInfo* m : ModelRegistry::builtin().list()) known += (known.empty() ? "" : ", ") + m->name;
  EXPECT_EQ(error_of(ModelRegistry::builtin(), "curiousity"), "unknown cognitive model 'curiousity' (known: " + known + ")");
}

TEST(ModelRegistry, UnknownParameterIsRejectedByName) {
  const std::string message =
      error_of(ModelRegistry::builtin(), "curiosity", ModelParams({{"fear_gain", 2.0}, {"fearr_gain", 1.0}}));
  EXPECT_EQ(message, "cognitive model 'curiosity' has no parameter fearr_gain");
  // the null model reads no parameter at all
  EXPECT_EQ(error_of(ModelRegistry::builtin(), "null", ModelParams({{"gain", 1.0}})),
            "cognitive model 'null' has no parameter gain");
}

TEST(ModelRegistry, BadParameterValueIsRejectedByTheModel) {
  EXPECT_NE(error_of(ModelRegistry::builtin(), "random", ModelParams({{"period_s", 0.0}})), "");
  EXPECT_NE(error_of(ModelRegistry::builtin(), "frontier", ModelParams({{"reached_m", -1.0}})), "");
  EXPECT_NE(error_of(ModelRegistry::builtin(), "curiosity", ModelParams({{"fear_decay_s", 0.0}})), "");
}

class Fixed final : public CognitiveModel {
 public:
  explicit Fixed(ModelContext& ctx) : gain_(ctx.params.get("gain", 0.5)) {}
  CoreCommands step(const CoreInput&) override { return {}; }
  std::vector<std::pair<std::string, double>> state() const override { return {{"gain", gain_}}; }

 private:
  double gain_;
};

TEST(ModelRegistry, ANewModelIsOneClassAndOneRegistration) {
  ModelRegistry registry;
  registry.add<Fixed>("fixed", "a test model");
  ASSERT_NE(registry.find("fixed"), nullptr);
  EXPECT_EQ(registry.find("other"), nullptr);
  ModelParams params({{"gain", 2.0}});
  const std::unique_ptr<CognitiveModel> model = registry.create("fixed", params, cranium::Random(1));
  EXPECT_EQ(model->state(), (std::vector<std::pair<std::string, double>>{{"gain", 2.0}}));
  EXPECT_EQ(error_of(registry, "missing"), "unknown cognitive model 'missing' (known: fixed)");
  registry.add<Fixed>("another", "a second test model");
  EXPECT_EQ(error_of(registry, "missing"), "unknown cognitive model 'missing' (known: another, fixed)");
}

TEST(ModelRegistry, RegisteringANameTwiceIsAnErrorNamingBothFiles) {
  ModelRegistry registry;
  registry.add<Fixed>("fixed", "first");
  EXPECT_THROW(registry.add<Fixed>("fixed", "second"), std::invalid_argument);
  const auto factory = [](ModelContext& ctx) { return std::make_unique<Fixed>(ctx); };
  registry.add("twin", "first", factory, "models/a_model.cpp");
  try {
    registry.add("twin", "second", factory, "models/b_model.cpp");
    ADD_FAILURE() << "a second 'twin' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cognitive model 'twin' is registered twice (models/a_model.cpp and models/b_model.cpp)");
  }
}

TEST(ModelRegistry, AFamilysMembersAreResolvedOnFirstUseOnceEach) {
  ModelRegistry registry;
  registry.add<Fixed>("fixed", "a test model");
  int resolved = 0;
  registry.add_family(
      "file:", "a model named by its file",
      [&](std::string_view name) {
        ++resolved;
        if (name == "file:missing") throw std::invalid_argument("missing: no such file");
        ModelInfo info;
        info.description = "from " + std::string(name);
        info.factory = [](ModelContext& ctx) { return std::make_unique<Fixed>(ctx); };
        return info;
      },
      [](std::string_view name, const std::string& base) { return "file:" + base + "/" + std::string(name.substr(5)); });
  const ModelInfo* a = registry.find("file:a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->name, "file:a");
  EXPECT_EQ(a->description, "from file:a");
  EXPECT_EQ(registry.find("file:a"), a);
  EXPECT_EQ(resolved, 1);
  const ModelRegistry copy = registry;  // shares what was resolved
  EXPECT_EQ(copy.find("file:a"), a);
  EXPECT_EQ(resolved, 1);
  try {
    registry.find("file:missing");
    ADD_FAILURE() << "an unresolvable member was found";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "missing: no such file");
  }
  EXPECT_EQ(registry.find("fil"), nullptr);
  EXPECT_EQ(registry.rebased("file:a", "/x"), "file:/x/a");
  EXPECT_EQ(registry.rebased("fixed", "/x"), "fixed");
  // a model registered by a family member's name is that model; its family is not asked
  registry.add<Fixed>("file:b", "registered");
  EXPECT_EQ(registry.find("file:b")->description, "registered");
  EXPECT_EQ(resolved, 2);
  EXPECT_EQ(registry.list().size(), 2u);  // the registered models, not the resolved members
  EXPECT_THROW(registry.add_family("file:", "again", nullptr), std::invalid_argument);
}

TEST(ModelParams, RecordsWhatTheModelRunsWith) {
  ModelParams params({{"a", 1.0}, {"b", 2.0}});
  EXPECT_DOUBLE_EQ(params.get("a", 9.0), 1.0);
  EXPECT_DOUBLE_EQ(params.get("c", 3.0), 3.0);  // a default
  EXPECT_EQ(params.unread(), (std::vector<std::string>{"b"}));
  EXPECT_EQ(params.used(), (std::map<std::string, double>{{"a", 1.0}, {"c", 3.0}}));
}

}  // namespace
}  // namespace cera::test
