#include <cranium/item.hpp>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace cranium {
namespace {

using testing::Mismatch;
using testing::Ping;
using testing::Pong;

TEST(Item, TypeOfIsOneKeyPerPayloadType) {
  EXPECT_EQ(type_of<Ping>(), type_of<Ping>());
  EXPECT_NE(type_of<Ping>(), type_of<Pong>());
  EXPECT_EQ(type_of<Ping>()->name, "ping");
  EXPECT_EQ(type_of<Ping>()->signal, Signal::none);
  EXPECT_EQ(type_of<Mismatch>()->signal, Signal::mismatch);
}

TEST(Item, AsReturnsPayloadOfItsTypeAndRefusesOthers) {
  ContentItem item;
  item.type = type_of<Ping>();
  item.payload = std::make_shared<const Ping>(42);
  EXPECT_TRUE(item.is<Ping>());
  EXPECT_FALSE(item.is<Pong>());
  EXPECT_EQ(item.as<Ping>().n, 42);
  try {
    (void)item.as<Pong>();
    FAIL() << "as<Pong>() on a ping item did not throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'ping'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'pong'"), std::string::npos) << e.what();
  }
}

TEST(Item, IdSplitsIntoWorkspaceAndSequence) {
  const ItemId id = (ItemId{3} << 48) | 12345;
  EXPECT_EQ(workspace_of(id), 3);
  EXPECT_EQ(sequence_of(id), 12345u);
}

TEST(Item, SignalsHaveNames) {
  EXPECT_EQ(to_string(Signal::none), "none");
  EXPECT_EQ(to_string(Signal::match), "match");
  EXPECT_EQ(to_string(Signal::mismatch), "mismatch");
  EXPECT_EQ(to_string(Signal::novelty), "novelty");
}

}  // namespace
}  // namespace cranium
