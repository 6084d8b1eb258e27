// null: no modulation. The core layer never sends a command, so the robot runs on its reflexes
// and on the mission layer's own behaviors (which then follow the most active novelty).
#include "cera/cognitive_model.hpp"

namespace cera::null_model {
namespace {

class NullModel final : public CognitiveModel {
 public:
  explicit NullModel(ModelContext&) {}
  CoreCommands step(const CoreInput&) override { return {}; }
};

}  // namespace

const RegisterModel<NullModel> registered{
    "null", "no modulation: the robot runs on reflexes and mission behaviors alone"};

}  // namespace cera::null_model
