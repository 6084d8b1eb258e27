// <events> and <expectations> in scenario files: read in file order, written back to the
// resolved scenario, and every malformed item a one-line "FILE:LINE: what was expected".
#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using testing::parse;
using testing::scenario_error;

const std::string kHead = "<scenario name=\"lists\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n";

std::string list_error(const std::string& body) {
  return scenario_error([&] { parse(kHead + body + "</scenario>"); });
}

const std::string kEvents = R"(  <events>
    <set at_s="1.5" path="noise.sonar.range_sd_m" value="0.05"/>
    <kill_sonar at_s="2" index="3"/>
    <stick_sonar at_s="2" index="4"/>
    <revive_sonar at_s="3" index="3"/>
    <kill_bumper at_s="4" index="9"/>
    <revive_bumper at_s="5" index="9"/>
    <drop_obstacle at_s="6" index="1" x="2.5" y="-1" theta="0.5"/>
    <park_obstacle at_s="7" index="1"/>
    <push at_s="8" fx="0" fy="-300" duration_ms="250"/>
    <set at_s="9" path="model.params.curiosity_gain" value="2"/>
  </events>
)";

const std::string kExpectations = R"(  <expectations>
    <metric path="bumper_events" max="3"/>
    <metric path="reflex_latency_ms.max" min="0" max="20"/>
    <coverage at_least="0.25" by_s="10"/>
    <bump_reflex within_ms="15" after_s="2" before_s="8"/>
    <post signal="mismatch" ws="physical" by="sonar_predictor_3" after_s="2" within_s="1"/>
  </expectations>
)";

TEST(ScenarioLists, EventsAreReadInFileOrderWithTheirLines) {
  const Scenario s = parse(kHead + kEvents + "</scenario>");
  ASSERT_EQ(s.events.size(), 10u);
  EXPECT_EQ(s.events[0].action, EventAction::set);
  EXPECT_EQ(s.events[0].at_ms, 1500);
  EXPECT_EQ(s.events[0].path, "noise.sonar.range_sd_m");
  EXPECT_EQ(s.events[0].value, "0.05");
  EXPECT_EQ(s.events[0].origin, "test.xml:4");
  EXPECT_EQ(s.events[1].action, EventAction::kill_sonar);
  EXPECT_EQ(s.events[1].index, 3);
  EXPECT_EQ(s.events[2].action, EventAction::stick_sonar);
  EXPECT_EQ(s.events[3].action, EventAction::revive_sonar);
  EXPECT_EQ(s.events[4].action, EventAction::kill_bumper);
  EXPECT_EQ(s.events[4].index, 9);
  EXPECT_EQ(s.events[5].action, EventAction::revive_bumper);
  EXPECT_EQ(s.events[6].action, EventAction::drop_obstacle);
  EXPECT_EQ(s.events[6].pose.x, 2.5);
  EXPECT_EQ(s.events[6].pose.y, -1.0);
  EXPECT_EQ(s.events[6].pose.theta, 0.5);
  EXPECT_EQ(s.events[7].action, EventAction::park_obstacle);
  EXPECT_EQ(s.events[8].action, EventAction::push);
  EXPECT_EQ(s.events[8].fy, -300.0);
  EXPECT_EQ(s.events[8].duration_ms, 250);
  EXPECT_EQ(s.events[9].path, "model.params.curiosity_gain");
  EXPECT_EQ(s.events[9].origin, "test.xml:13");
}

TEST(ScenarioLists, ExpectationsAreReadWithTheirBounds) {
  const Scenario s = parse(kHead + kExpectations + "</scenario>");
  ASSERT_EQ(s.expectations.size(), 5u);
  EXPECT_EQ(s.expectations[0].kind, ExpectationKind::metric);
  EXPECT_EQ(s.expectations[0].path, "bumper_events");
  EXPECT_FALSE(s.expectations[0].min.has_value());
  EXPECT_EQ(s.expectations[0].max, 3.0);
  EXPECT_EQ(s.expectations[1].min, 0.0);
  EXPECT_EQ(s.expectations[2].kind, ExpectationKind::coverage);
  EXPECT_EQ(s.expectations[2].at_least, 0.25);
  EXPECT_EQ(s.expectations[2].by_s, 10.0);
  EXPECT_EQ(s.expectations[3].kind, ExpectationKind::bump_reflex);
  EXPECT_EQ(s.expectations[3].within_ms, 15.0);
  EXPECT_EQ(s.expectations[3].before_s, 8.0);
  EXPECT_EQ(s.expectations[4].kind, ExpectationKind::post);
  EXPECT_EQ(s.expectations[4].signal, "mismatch");
  EXPECT_EQ(s.expectations[4].workspace, "physical");
  EXPECT_EQ(s.expectations[4].by, "sonar_predictor_3");
  EXPECT_EQ(s.expectations[4].within_s, 1.0);
  EXPECT_EQ(s.expectations[4].origin, "test.xml:8");
}

TEST(ScenarioLists, TheResolvedScenarioWritesBothListsBackWithTheirDefaults) {
  const Scenario s = parse(kHead + kEvents + kExpectations + "</scenario>");
  const std::string xml = to_xml(s);
  for (const char* expected : {"<events>", "<kill_sonar at_s=\"2\" index=\"3\"/>",
                               "<drop_obstacle at_s=\"6\" index=\"1\" x=\"2.5\" y=\"-1\" theta=\"0.5\"/>",
                               "<push at_s=\"8\" fx=\"0\" fy=\"-300\" duration_ms=\"250\"/>",
                               "<set at_s=\"9\" path=\"model.params.curiosity_gain\" value=\"2\"/>", "<expectations>",
                               "<metric path=\"bumper_events\" max=\"3\"/>",
                               "<bump_reflex within_ms=\"15\" after_s=\"2\" before_s=\"8\"/>",
                               "<post signal=\"mismatch\" ws=\"physical\" by=\"sonar_predictor_3\" after_s=\"2\" within_s=\"1\"/>"}) {
    EXPECT_NE(xml.find(expected), std::string::npos) << expected << "\n" << xml;
  }
  // defaults are written out: a bump_reflex with none given
  const std::string defaults = to_xml(parse(kHead + "  <expectations><bump_reflex/></expectations>\n</scenario>"));
  EXPECT_NE(defaults.find("<bump_reflex within_ms=\"20\" after_s=\"0\"/>"), std::string::npos) << defaults;
  const Scenario back = parse_scenario(xml, "back.xml", "/");
  EXPECT_EQ(to_xml(back), xml);
  EXPECT_EQ(back.events.size(), 10u);
  EXPECT_EQ(back.expectations.size(), 5u);
  // a scenario without lists writes neither element
  EXPECT_EQ(to_xml(parse(kHead + "</scenario>")).find("<events"), std::string::npos);
}

TEST(ScenarioLists, MalformedEventsNameTheirLine) {
  EXPECT_EQ(list_error("  <events>\n    <teleport at_s=\"1\"/>\n  </events>\n"),
            "test.xml:4: unknown element <teleport> in <events> (expected one of: set, kill_sonar, stick_sonar, "
            "revive_sonar, kill_bumper, revive_bumper, drop_obstacle, park_obstacle, push)");
  EXPECT_EQ(list_error("  <events>\n    <kill_sonar index=\"1\"/>\n  </events>\n"),
            "test.xml:4: <kill_sonar> needs attribute 'at_s'");
  EXPECT_EQ(list_error("  <events>\n    <kill_sonar at_s=\"1\" index=\"8\"/>\n  </events>\n"),
            "test.xml:4: events.kill_sonar.index: expected a transducer index in [0, 7], got '8'");
  EXPECT_EQ(list_error("  <events>\n    <kill_bumper at_s=\"1\" index=\"10\"/>\n  </events>\n"),
            "test.xml:4: events.kill_bumper.index: expected a bumper panel index in [0, 9], got '10'");
  EXPECT_EQ(list_error("  <events>\n    <kill_sonar at_s=\"-1\" index=\"1\"/>\n  </events>\n"),
            "test.xml:4: events.kill_sonar.at_s: expected a number in [0, 10000000000], got '-1'");
  EXPECT_EQ(list_error("  <events>\n    <kill_sonar at_s=\"1.0005\" index=\"1\"/>\n  </events>\n"),
            "test.xml:4: events.kill_sonar.at_s: expected a whole number of milliseconds, got '1.0005'");
  EXPECT_EQ(list_error("  <events>\n    <push at_s=\"1\" fx=\"1\" fy=\"2\" duration_ms=\"5\" fz=\"3\"/>\n  </events>\n"),
            "test.xml:4: unknown attribute 'fz' of <push> (expected one of: at_s, fx, fy, duration_ms)");
  EXPECT_EQ(list_error("  <events>\n    <set at_s=\"1\" path=\"robot.sonar.max_range_m\" value=\"3\"/>\n  </events>\n"),
            "test.xml:4: events.set: path: expected a noise.* parameter or model.params.<name> (what can change "
            "during an episode), got 'robot.sonar.max_range_m'");
  EXPECT_EQ(list_error("  <events>\n    <set at_s=\"1\" path=\"noise.sonar.dropout_probability\" value=\"2\"/>\n  </events>\n"),
            "test.xml:4: events.set: value: noise.sonar.dropout_probability: expected a number in [0, 1], got '2'");
  EXPECT_EQ(list_error("  <events>\n    <set at_s=\"1\" path=\"model.params.gain\" value=\"high\"/>\n  </events>\n"),
            "test.xml:4: events.set: expected a number, got 'high'");
  EXPECT_EQ(list_error("  <events at=\"1\">\n  </events>\n"), "test.xml:3: unknown attribute 'at' of <events> (it has none)");
  EXPECT_EQ(list_error("  <events>\n    <push at_s=\"1\" fx=\"1\" fy=\"2\" duration_ms=\"5\">hard</push>\n  </events>\n"),
            "test.xml:4: <push> takes attributes only, no content");
  EXPECT_EQ(list_error("  <events/>\n  <events/>\n"), "test.xml:4: duplicate element <events> (first given at test.xml:3)");
}

TEST(ScenarioLists, MalformedExpectationsNameTheirLine) {
  const std::string bad_path = list_error("  <expectations>\n    <metric path=\"coverage\" min=\"1\"/>\n  </expectations>\n");
  EXPECT_EQ(bad_path.rfind("test.xml:4: expectations.metric: path: expected a number of metrics.json (one of: ", 0), 0u)
      << bad_path;
  EXPECT_NE(bad_path.find("reflex_latency_ms.max"), std::string::npos) << bad_path;
  EXPECT_NE(bad_path.find("counts.physical.evicted"), std::string::npos) << bad_path;
  EXPECT_NE(bad_path.find("time_to_coverage_s.0.5"), std::string::npos) << bad_path;
  EXPECT_EQ(bad_path.find("wall_time_s"), std::string::npos) << bad_path;  // depends on the wall clock
  EXPECT_EQ(list_error("  <expectations>\n    <metric path=\"bumper_events\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.metric: expected attribute 'min' or 'max' (or both)");
  EXPECT_EQ(list_error("  <expectations>\n    <metric path=\"bumper_events\" min=\"3\" max=\"1\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.metric: expected min <= max");
  EXPECT_EQ(list_error("  <expectations>\n    <coverage by_s=\"3\"/>\n  </expectations>\n"),
            "test.xml:4: <coverage> needs attribute 'at_least'");
  EXPECT_EQ(list_error("  <expectations>\n    <coverage at_least=\"60%\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.coverage.at_least: expected a number in [0, 1], got '60%'");
  EXPECT_EQ(list_error("  <expectations>\n    <bump_reflex after_s=\"5\" before_s=\"5\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.bump_reflex: expected before_s > after_s");
  EXPECT_EQ(list_error("  <expectations>\n    <post ws=\"mission\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.post: expected attribute 'type' or 'signal' (or both)");
  EXPECT_EQ(list_error("  <expectations>\n    <post signal=\"surprise\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.post: signal: expected match, mismatch or novelty, got 'surprise'");
  EXPECT_EQ(list_error("  <expectations>\n    <post signal=\"match\" ws=\"core\"/>\n  </expectations>\n"),
            "test.xml:4: expectations.post: ws: expected physical or mission, got 'core'");
}

// What the file alone cannot tell: the world's obstacles, the model's parameters, the trace.
TEST(ScenarioLists, ResolvingChecksObstaclesModelParametersAndTheTraceLevel) {
  const auto resolve_error = [](const std::string& body) {
    return scenario_error([&] { resolve_scenario(parse(kHead + body + "</scenario>")); });
  };
  EXPECT_EQ(resolve_error("  <events>\n    <drop_obstacle at_s=\"1\" index=\"9\" x=\"1\" y=\"1\"/>\n  </events>\n"),
            "test.xml:4: events.drop_obstacle.index: the world has 4 spare obstacles (obstacle0..3), got 9");
  EXPECT_EQ(resolve_error("  <events>\n    <set at_s=\"1\" path=\"model.params.boldness\" value=\"1\"/>\n  </events>\n"),
            "test.xml:4: model.params.boldness: cognitive model 'curiosity' has no parameter 'boldness'");
  EXPECT_EQ(resolve_error("  <trace level=\"commands\"/>\n  <expectations>\n    <post signal=\"mismatch\"/>\n"
                          "  </expectations>\n"),
            "test.xml:5: expectations.post: expected trace.level standard or full (posts are not traced at commands)");
  EXPECT_EQ(resolve_error(kEvents + kExpectations), "");
}

}  // namespace
}  // namespace experiments
