// random: attention without a reason. Every period it points the contextual J-index at a
// random place around the robot. A control condition: any model worth studying should beat it.
#include "cera/cognitive_model.hpp"

namespace cera::random_model {
namespace {

class RandomModel final : public CognitiveModel {
 public:
  explicit RandomModel(ModelContext& ctx)
      : random_(ctx.random),
        period_ms_(cranium::AgentClock::from_seconds(ctx.params.get("period_s", 4.0))),
        min_distance_(ctx.params.get("min_distance_m", 1.0)),
        max_distance_(ctx.params.get("max_distance_m", 4.0)) {
    if (period_ms_ <= 0 || min_distance_ < 0 || max_distance_ < min_distance_)
      throw std::invalid_argument("random model: need period_s > 0 and 0 <= min_distance_m <= max_distance_m");
  }

  CoreCommands step(const CoreInput& in) override {
    CoreCommands out;
    if (in.now_ms < next_ms_) return out;
    next_ms_ = in.now_ms + period_ms_;
    const double bearing = random_.uniform(-kPi, kPi);
    const double distance = random_.uniform(min_distance_, max_distance_);
    Attention a;
    a.target = OdometryPoint(in.pose.position() + distance * unit(bearing));
    a.reason = "random";
    out.attention = a;
    return out;
  }

 private:
  cranium::Random random_;
  cranium::TimeMs period_ms_;
  double min_distance_;
  double max_distance_;
  cranium::TimeMs next_ms_ = 0;
};

}  // namespace

const RegisterModel<RandomModel> registered{
    "random", "random attention: a random nearby focus every few seconds"};

}  // namespace cera::random_model
