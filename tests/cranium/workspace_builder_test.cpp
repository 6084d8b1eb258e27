// Build, wire, validate (src/cranium/src/workspace_builder.cpp).
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;

auto nothing() {
  return [](ProcessorContext&, std::span<const ItemView>) {};
}

class WorkspaceBuilderTest : public ::testing::Test {
 protected:
  AgentClock clock;
  SequentialExecutor executor;
  WorkspaceBuilder builder() { return WorkspaceBuilder("physical", clock, executor); }

  // The WiringError message of building b, which must fail.
  static std::string wiring_error(WorkspaceBuilder& b) {
    try {
      b.build();
    } catch (const WiringError& e) {
      return e.what();
    }
    ADD_FAILURE() << "build() did not throw WiringError";
    return {};
  }
};

#define EXPECT_MENTIONS(message, part) \
  EXPECT_NE((message).find(part), std::string::npos) << "message: " << (message)

TEST_F(WorkspaceBuilderTest, BuildsValidWiring) {
  auto b = builder();
  b.set_id(5)
      .accept_external<Ping>()
      .add(processor("a", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}}, nothing()))
      .add(processor("b", {.inputs = {type_of<Pong>()}, .queries = {type_of<Ping>()}}, nothing()));
  auto ws = b.build();
  EXPECT_EQ(ws->name(), "physical");
  EXPECT_EQ(ws->id(), 5);
  EXPECT_EQ(ws->scheduling(), Scheduling::rounds);
  EXPECT_EQ(ws->processor_activation("a"), 0.0);
  EXPECT_EQ(ws->processor_activation("b"), 0.0);
}

TEST_F(WorkspaceBuilderTest, DuplicateProcessorNameIsRejectedByName) {
  auto b = builder();
  b.accept_external<Ping>()
      .add(processor("twin", {.inputs = {type_of<Ping>()}}, nothing()))
      .add(processor("twin", {.inputs = {type_of<Ping>()}}, nothing()));
  const std::string message = wiring_error(b);
  EXPECT_MENTIONS(message, "'twin'");
  EXPECT_MENTIONS(message, "'physical'");
}

TEST_F(WorkspaceBuilderTest, InputThatNobodyWritesIsRejectedNamingProcessorAndType) {
  auto b = builder();
  b.accept_external<Ping>()
      .add(processor("ok", {.inputs = {type_of<Ping>()}}, nothing()))
      .add(processor("starved", {.inputs = {type_of<Pong>()}}, nothing()));
  const std::string message = wiring_error(b);
  EXPECT_MENTIONS(message, "'starved'");
  EXPECT_MENTIONS(message, "'pong'");
  EXPECT_MENTIONS(message, "input");
  EXPECT_MENTIONS(message, "'physical'");
}

TEST_F(WorkspaceBuilderTest, QueryThatNobodyWritesIsRejectedNamingProcessorAndType) {
  auto b = builder();
  b.accept_external<Ping>().add(
      processor("curious", {.inputs = {type_of<Ping>()}, .queries = {type_of<Composite>()}}, nothing()));
  const std::string message = wiring_error(b);
  EXPECT_MENTIONS(message, "'curious'");
  EXPECT_MENTIONS(message, "'composite'");
  EXPECT_MENTIONS(message, "query");
}

TEST_F(WorkspaceBuilderTest, InputFromAnotherProcessorOrFromOutsideIsEnough) {
  auto b = builder();
  b.accept_external<Ping>()
      .add(processor("reads_ping", {.inputs = {type_of<Ping>()}}, nothing()))  // from outside
      .add(processor("reads_pong", {.inputs = {type_of<Pong>()}}, nothing()))  // from "writes"
      .add(processor("writes", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}}, nothing()));
  EXPECT_NO_THROW(b.build());
}

TEST_F(WorkspaceBuilderTest, FreeRunningOnAnExecutorThatCannotRunTasksIsRejected) {
  auto b = builder();
  b.set_scheduling(Scheduling::free_running).accept_external<Ping>();
  const std::string message = wiring_error(b);
  EXPECT_MENTIONS(message, "free_running");
  EXPECT_MENTIONS(message, "'physical'");
}

TEST_F(WorkspaceBuilderTest, NamelessOrNullTypedProcessorsAreRejected) {
  auto nameless = builder();
  nameless.accept_external<Ping>().add(processor("", {.inputs = {type_of<Ping>()}}, nothing()));
  EXPECT_MENTIONS(wiring_error(nameless), "empty name");

  auto null_type = builder();
  null_type.add(processor("broken", {.outputs = {nullptr}}, nothing()));
  EXPECT_MENTIONS(wiring_error(null_type), "'broken'");

  EXPECT_THROW(builder().add(nullptr), std::invalid_argument);
  EXPECT_THROW(builder().accept_external(nullptr), std::invalid_argument);
}

TEST_F(WorkspaceBuilderTest, TypeAcceptedFromTwoSourcesIsRejected) {
  auto b = builder();
  b.accept_external<Ping>("sonar").accept_external<Ping>("bumper");
  const std::string message = wiring_error(b);
  EXPECT_MENTIONS(message, "'sonar'");
  EXPECT_MENTIONS(message, "'bumper'");
  auto same = builder();
  same.accept_external<Ping>("sonar").accept_external<Ping>("sonar");
  EXPECT_NO_THROW(same.build());
}

TEST_F(WorkspaceBuilderTest, ParametersOutOfRangeAreRejectedByName) {
  const auto message = [&](auto change) {
    WorkspaceParams p;
    change(p);
    try {
      builder().set_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.item_threshold = -0.1; }), "item_threshold");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.processor_threshold = 2; }), "processor_threshold");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.decay_rate_per_s = -1; }), "decay_rate_per_s");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.capacity = 0; }), "capacity");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.item_ttl_ms = 0; }), "item_ttl_ms");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.salience_weight = 1.5; }), "salience_weight");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.neutral_relevance = NAN; }), "neutral_relevance");
  EXPECT_MENTIONS(message([](WorkspaceParams& p) { p.max_rounds_per_cycle = 0; }), "max_rounds_per_cycle");
  EXPECT_EQ(message([](WorkspaceParams&) {}), "accepted");
}

TEST_F(WorkspaceBuilderTest, ABuilderBuildsOnce) {
  auto b = builder();
  b.accept_external<Ping>();
  EXPECT_NO_THROW(b.build());
  EXPECT_THROW(b.build(), std::logic_error);
  EXPECT_THROW(b.set_id(1), std::logic_error);
}

}  // namespace
}  // namespace cranium
