// null: no modulation. The core layer never sends a command, so the robot runs on its reflexes
// and on the mission layer's own behaviors (which then follow the most active novelty).
#include "cera/cognitive_model.hpp"

namespace cera {
namespace {

class NullModel final : public CognitiveModel {
 public:
  explicit NullModel(ModelContext&) {}
  CoreCommands step(const CoreInput&) override { return {}; }
};

}  // namespace

std::unique_ptr<CognitiveModel> make_null_model(ModelContext& ctx) { return std::make_unique<NullModel>(ctx); }

}  // namespace cera
