// The null model (src/cera/core/models/null_model.cpp): no modulation, whatever reaches it.
#include <gtest/gtest.h>

#include "core/core_test_support.hpp"

namespace cera::test {
namespace {

TEST(NullModel, NeverModulates) {
  std::unique_ptr<CognitiveModel> model = make_model("null");
  CoreInput in = input_at(0, {});
  in.explicit_content.push_back(novelty(1, {2, 0}, 2.0, 50));
  in.map = corridor_map({});
  for (int i = 0; i < 10; ++i) {
    in.now_ms = i * 100;
    const CoreCommands c = model->step(in);
    EXPECT_FALSE(c.attention);
    EXPECT_FALSE(c.physical);
    EXPECT_FALSE(c.mission);
  }
  EXPECT_TRUE(model->state().empty());
}

}  // namespace
}  // namespace cera::test
