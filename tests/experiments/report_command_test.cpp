// The episode report (experiments/report.hpp) on a real episode: the reflex scenario, shortened,
// in which the robot is pushed into a wall at t = 2 s. The page's data is checked against the
// trace it summarises; `cera report` against bad folders. The page in a browser: tests/browser.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "experiments/cli.hpp"
#include "experiments/episode.hpp"
#include "experiments/report.hpp"
#include "experiments_test_support.hpp"
#include "report_data.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments {
namespace {

using nlohmann::json;
using testing::CliRun;
CliRun report_cli(const std::vector<std::string>& args) { return testing::run_cli_captured(args); }

std::size_t line_count(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// The full id of a compact one (report_data.hpp): a number is local to workspace `ws`.
std::uint64_t full_item_id(const json& compact, const json& trace, const std::string& ws) {
  if (compact.is_string()) return std::stoull(compact.get<std::string>());
  return trace["workspaces"][ws].get<std::uint64_t>() + compact.get<std::uint64_t>();
}

class EpisodeReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("EpisodeReport");
    Scenario s = load_scenario(testing::source_dir() / "scenarios/regression/reflex_bump.xml");
    set_parameter(s, "run.duration_s", "3.5", "test");
    EpisodeOptions o;
    o.out_dir = dir_->path() / "episode";
    o.write_report = true;
    ASSERT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
    lines_ = new std::vector<json>();
    std::istringstream in(testing::read_trace(o.out_dir));
    for (std::string l; std::getline(in, l);) lines_->push_back(json::parse(l));
    data_ = new json(testing::report_page_data(o.out_dir / "report.html"));
  }
  static void TearDownTestSuite() {
    delete data_;
    delete lines_;
    delete dir_;
  }
  static std::filesystem::path episode() { return dir_->path() / "episode"; }
  static const json& trace() { return (*data_)["trace"]; }
  // A copy of the episode's folder to spoil.
  static std::filesystem::path copy(const std::string& name) {
    const std::filesystem::path to = dir_->path() / name;
    std::filesystem::remove_all(to);
    std::filesystem::copy(episode(), to);
    return to;
  }
  static inline testing::TempDir* dir_ = nullptr;
  static inline std::vector<json>* lines_ = nullptr;
  static inline json* data_ = nullptr;
};

TEST_F(EpisodeReport, TheEpisodeWritesItsReportBeforeMetricsAndThePageNeedsNoNetwork) {
  EXPECT_FALSE(std::filesystem::exists(episode() / "report.tmp.html"));
  const json metrics = json::parse(testing::read_file(episode() / "metrics.json"));
  EXPECT_EQ((*data_)["format"], "cera-episode-report");
  EXPECT_EQ((*data_)["metrics"]["status"], "completed");
  EXPECT_EQ((*data_)["metrics"]["seed"], metrics["seed"]);
  for (const json& w : metrics["warnings"]) EXPECT_EQ(w.get<std::string>().find("report.html"), std::string::npos) << w;
  EXPECT_TRUE((*data_)["video"].is_null());  // the scenario has no video
  const std::string html = testing::read_file(episode() / "report.html");
  // nothing loaded from elsewhere: no URL, no external script or stylesheet
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("rel=\"stylesheet\""), std::string::npos);
  EXPECT_EQ(html.find("{{"), std::string::npos) << "a template key left unfilled";
  // the settings: the resolved scenario, row by row
  bool duration = false;
  for (const json& row : (*data_)["scenario"]) duration = duration || (row[0] == "run.duration_s" && row[1] == "3.5");
  EXPECT_TRUE(duration) << (*data_)["scenario"].dump();
}

TEST_F(EpisodeReport, EachTicksCompetitionIsTheTracesRecordNearestIt) {
  ASSERT_EQ(trace()["period_ms"], 100);
  ASSERT_EQ(trace()["ticks"], trace()["end_ms"].get<int>() / 100 + 1);
  for (const std::string ws : {"physical", "mission"}) {
    const json& records = trace()["competitions"][ws];
    ASSERT_EQ(records.size(), trace()["ticks"].get<std::size_t>()) << ws;
    std::size_t checked = 0;
    for (std::size_t k = 0; k < records.size(); ++k) {
      // the nearest record in the trace (the earlier on a tie), within half a period
      const json* nearest = nullptr;
      long best = 51;
      for (const json& j : *lines_) {
        if (j["ev"] != "competition" || j["ws"] != ws) continue;
        const long d = std::labs(j["t"].get<long>() - static_cast<long>(k) * 100);
        if (d < best) best = d, nearest = &j;
      }
      if (!nearest) {
        EXPECT_TRUE(records[k].is_null()) << ws << " tick " << k;
        continue;
      }
      ASSERT_FALSE(records[k].is_null()) << ws << " tick " << k;
      EXPECT_EQ(records[k][0], (*nearest)["t"]);
      std::vector<std::uint64_t> winners;
      for (const json& w : records[k][2]) winners.push_back(full_item_id(w, trace(), ws));
      EXPECT_EQ(winners, (*nearest)["winners"].get<std::vector<std::uint64_t>>()) << ws << " tick " << k;
      EXPECT_EQ(records[k][3].size(), (*nearest)["candidates"].size());
      ++checked;
    }
    EXPECT_GT(checked, 30u) << ws;
  }
}

TEST_F(EpisodeReport, EveryWinnersProvenanceIsInThePageDownToRawSensorItems) {
  ASSERT_TRUE(trace()["items_complete"].get<bool>());
  // the columns decoded (report_data.hpp): id -> [t, kind, activation, [full ids of its sources]]
  std::map<std::uint64_t, std::tuple<long, json, double, std::vector<std::uint64_t>>> items;
  for (const auto& [ws, c] : trace()["items"].items()) {
    std::uint64_t id = trace()["workspaces"][ws].get<std::uint64_t>();
    long t = 0;
    std::size_t from = 0;
    ASSERT_EQ(c["t"].size(), c["id"].size());
    for (std::size_t i = 0; i < c["id"].size(); ++i) {
      id += c["id"][i].get<std::uint64_t>();
      t += c["t"][i].get<long>();
      std::vector<std::uint64_t> sources;
      for (std::size_t k = 0; k < c["sources"][i].get<std::size_t>(); ++k, ++from) {
        const json& f = c["from"][from];
        sources.push_back(f.is_string() ? std::stoull(f.get<std::string>()) : id - f.get<std::uint64_t>());
      }
      items[id] = {t, trace()["kinds"][c["kind"][i].get<std::size_t>()], c["activation"][i].get<double>(), sources};
    }
    EXPECT_EQ(from, c["from"].size()) << ws;
  }
  std::map<std::uint64_t, const json*> posts;
  for (const json& j : *lines_) {
    if (j["ev"] == "post") posts[j["id"].get<std::uint64_t>()] = &j;
  }
  std::vector<std::pair<std::uint64_t, std::string>> todo;
  for (const std::string ws : {"physical", "mission"}) {
    for (const json& r : trace()["competitions"][ws]) {
      if (r.is_null()) continue;
      for (const json& w : r[2]) todo.emplace_back(full_item_id(w, trace(), ws), ws);
    }
  }
  ASSERT_FALSE(todo.empty());
  std::set<std::uint64_t> seen;
  std::size_t raw = 0;
  while (!todo.empty()) {
    const auto [id, ws] = todo.back();
    todo.pop_back();
    if (!seen.insert(id).second) continue;
    const auto post = posts.find(id);
    if (post == posts.end()) {
      EXPECT_EQ(items.count(id), 0u) << id;  // posted before the trace began: the page says so
      continue;
    }
    ASSERT_EQ(items.count(id), 1u) << "item " << id << " is not in the page";
    const auto& [t, kind, activation, from] = items[id];
    const json& p = *post->second;
    EXPECT_EQ(t, p["t"].get<long>());
    EXPECT_EQ(trace()["strings"][kind[0].get<std::size_t>()], p["type"]);
    EXPECT_EQ(trace()["strings"][kind[1].get<std::size_t>()], p["by"]);
    if (p["activation"].is_number()) {
      EXPECT_NEAR(activation, p["activation"].get<double>(), 5e-4 * std::abs(activation)) << id;
    }
    EXPECT_EQ(from, p["from"].get<std::vector<std::uint64_t>>()) << id;
    if (from.empty()) {
      EXPECT_TRUE(p["type"].get<std::string>().starts_with("raw_")) << p.dump();
      ++raw;
    }
    for (const std::uint64_t f : from) todo.emplace_back(f, p["ws"]);
  }
  EXPECT_GT(raw, 0u);
}

TEST_F(EpisodeReport, TheTimelinesMarksAreTheTracesEvents) {
  std::vector<json> presses, context;
  std::vector<int> mismatch(trace()["end_ms"].get<int>() / 1000 + 1, 0);
  for (const json& j : *lines_) {
    if (j["ev"] == "post" && j["type"] == "raw_bumper_contact" && j["data"]["pressed"] == true) presses.push_back(j["t"]);
    if (j["ev"] == "context") context.push_back(j["t"]);
    if (j["ev"] == "post" && j.value("signal", "") == "mismatch" && !j["by"].get<std::string>().starts_with("link:")) {
      ++mismatch[j["t"].get<std::size_t>() / 1000];
    }
  }
  ASSERT_FALSE(presses.empty()) << "the episode has no bump";
  std::vector<json> bumps;
  for (const json& b : trace()["bumps"]) bumps.push_back(b[0]);
  EXPECT_EQ(bumps, presses);
  std::vector<json> marks;
  for (const json& c : trace()["context"]) marks.push_back(c[0]);
  EXPECT_EQ(marks, context);
  EXPECT_EQ(trace()["signals"]["mismatch"].get<std::vector<int>>(), mismatch);
  EXPECT_FALSE(trace()["reflexes"].empty());
  EXPECT_FALSE(trace()["state_names"].empty());
  EXPECT_EQ(trace()["pose"].size(), 3 * trace()["ticks"].get<std::size_t>());
}

TEST_F(EpisodeReport, CeraReportRewritesItFromTheFolder) {
  const std::filesystem::path dir = copy("rewritten");
  std::filesystem::remove(dir / "report.html");
  const CliRun r = report_cli({"report", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with((dir / "report.html").string() + ": ")) << r.out;
  json again = testing::report_page_data(dir / "report.html");
  // the episode wrote its page before metrics.json's final wall time
  EXPECT_EQ(again["metrics"], json::parse(testing::read_file(dir / "metrics.json")));
  EXPECT_EQ(again["trace"], trace());
}

// The summary the episode builds from its lines as they are written (report_data.hpp's
// EpisodeSummary) is the one read back from the trace: fed the trace's frames, it gives the same
// data; a frame left out shows (the comparison can fail); a line the reader would refuse makes it
// unusable and the report reads the trace instead.
TEST_F(EpisodeReport, TheSummaryBuiltFromTheFramesAsWrittenIsTheOneReadFromTheTrace) {
  const std::string metrics = testing::read_file(episode() / "metrics.json");
  const json from_trace = detail::episode_report_data(episode(), metrics);
  const tracing::TraceReader reader(episode());
  const std::size_t frames = reader.index().frames.size();
  ASSERT_GE(frames, 2u);
  detail::EpisodeSummary summary(episode() / "trace.jsonl.zst");
  for (std::size_t i = 0; i < frames; ++i) summary.frame(*reader.frame(i));
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(detail::episode_report_data(episode(), metrics, &summary), from_trace);
  EXPECT_FALSE(from_trace["trace"]["items"].empty());

  detail::EpisodeSummary missing(episode() / "trace.jsonl.zst");
  for (std::size_t i = 1; i < frames; ++i) missing.frame(*reader.frame(i));  // frame 0 left out
  ASSERT_TRUE(missing.ok());
  EXPECT_NE(detail::episode_report_data(episode(), metrics, &missing)["trace"], from_trace["trace"]);

  detail::EpisodeSummary spoiled(episode() / "trace.jsonl.zst");
  spoiled.frame(*reader.frame(0));
  spoiled.frame("not a trace line\n");
  EXPECT_FALSE(spoiled.ok());
  EXPECT_EQ(detail::episode_report_data(episode(), metrics, &spoiled), from_trace);  // read from the trace
}

// finish_in_background(): the same summary from another thread, and the same error.
TEST_F(EpisodeReport, TheSummaryFinishedInTheBackgroundIsTheSameAndSoAreItsErrors) {
  const std::string metrics = testing::read_file(episode() / "metrics.json");
  const json from_trace = detail::episode_report_data(episode(), metrics);
  const tracing::TraceReader reader(episode());
  detail::EpisodeSummary summary(episode() / "trace.jsonl.zst");
  for (std::size_t i = 0; i < reader.index().frames.size(); ++i) summary.frame(*reader.frame(i));
  ASSERT_TRUE(summary.ok());
  summary.finish_in_background();
  summary.finish_in_background();  // once is enough
  EXPECT_EQ(detail::episode_report_data(episode(), metrics, &summary), from_trace);

  // a body state without its pose: taken as the lines go by, read at the end
  const std::string no_pose =
      R"({"t":0,"ws":"physical","ev":"post","id":281474976710666,"type":"body_state","by":"proprioception",)"
      R"("activation":0.5,"salience":0.5,"from":[],"j":[[0,0,0]],"dims":{"frame":1},"data":{"v":0,"w":0,"time":0}})"
      "\n";
  const auto error_of = [&](bool background) {
    detail::EpisodeSummary spoiled(episode() / "trace.jsonl.zst");
    spoiled.frame(no_pose);
    EXPECT_TRUE(spoiled.ok());
    if (background) spoiled.finish_in_background();
    try {
      spoiled.finish();
    } catch (const tracing::TraceError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string error = error_of(false);
  EXPECT_NE(error.find("trace.jsonl.zst: expected the documented fields"), std::string::npos) << error;
  EXPECT_EQ(error_of(true), error);
}

TEST_F(EpisodeReport, ABadFolderIsOneLineAndExitCode2AndLeavesNoPage) {
  struct Case {
    std::string name;
    std::function<void(const std::filesystem::path&)> spoil;
    std::string file;     // the file the message names
    std::string expects;  // in the message
  };
  const std::vector<Case> cases = {
      {"truncated", [](const std::filesystem::path& d) { std::filesystem::resize_file(d / "trace.jsonl.zst", std::filesystem::file_size(d / "trace.jsonl.zst") / 2); },
       "trace.jsonl.zst", ": truncated: "},
      {"no_index", [](const std::filesystem::path& d) { std::filesystem::remove(d / "trace.index.json"); }, "trace.index.json", ": cannot open"},
      {"no_trace", [](const std::filesystem::path& d) {
         std::filesystem::remove(d / "trace.index.json");
         std::filesystem::remove(d / "trace.jsonl.zst");
       }, "trace.index.json", ": cannot open"},
      {"not_an_episode", [](const std::filesystem::path& d) { std::filesystem::remove(d / "metrics.json"); }, "metrics.json",
       ": no such file (expected a finished episode's folder"},
      {"bad_metrics", [](const std::filesystem::path& d) { testing::write_file(d / "metrics.json", "{\"status\": \"compl"); },
       "metrics.json", ": expected the JSON object"},
      {"bad_scenario", [](const std::filesystem::path& d) { testing::write_file(d / "scenario.xml", "<scenario name=\"x\">\n<run"); },
       "scenario.xml", ": expected the scenario's XML"},
  };
  for (const Case& c : cases) {
    const std::filesystem::path dir = copy(c.name);
    std::filesystem::remove(dir / "report.html");
    c.spoil(dir);
    const CliRun r = report_cli({"report", dir.string()});
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(r.err.starts_with("cera: " + (dir / c.file).string())) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expects), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(line_count(r.err), 1u) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
    EXPECT_FALSE(std::filesystem::exists(dir / "report.html")) << c.name;
    EXPECT_FALSE(std::filesystem::exists(dir / "report.tmp.html")) << c.name;
  }
  const CliRun none = report_cli({"report", (dir_->path() / "nowhere").string()});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.err, "cera: " + (dir_->path() / "nowhere").string() + ": no such folder\n");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"report"}, {"report", "a", "b"}, {"report", "--x"}}) {
    const CliRun r = report_cli(args);
    EXPECT_EQ(r.code, 2) << args.size();
    EXPECT_TRUE(r.err.starts_with("cera: report: expected one episode or sweep folder")) << r.err;
    EXPECT_NE(r.err.find("usage: cera report DIR"), std::string::npos) << r.err;
  }
}

TEST_F(EpisodeReport, AnUnwritablePageIsOneLineAndExitCode3) {
  // a full disk (/dev/full takes no byte), then a place the page cannot be renamed to; root
  // ignores permissions, so a read-only folder would not do
  const std::filesystem::path full = copy("full_disk");
  std::filesystem::remove(full / "report.html");
  std::filesystem::create_symlink("/dev/full", full / "report.tmp.html");
  CliRun r = report_cli({"report", full.string()});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err, "cera: " + (full / "report.html").string() + ": cannot write the file: No space left on device\n");
  EXPECT_FALSE(std::filesystem::exists(full / "report.html"));
  EXPECT_FALSE(std::filesystem::is_symlink(full / "report.tmp.html"));  // what was written is gone

  const std::filesystem::path taken = copy("taken");
  std::filesystem::remove(taken / "report.html");
  std::filesystem::create_directories(taken / "report.html" / "x");
  r = report_cli({"report", taken.string()});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(r.err.starts_with("cera: " + (taken / "report.html").string() + ": cannot rename")) << r.err;
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
}

// A one-second episode of `cera run` with the given flags, into dir.
int run_one_second(const std::filesystem::path& dir, std::vector<std::string> flags) {
  const std::filesystem::path scenario = dir.parent_path() / (dir.filename().string() + ".xml");
  testing::write_file(scenario, "<scenario name=\"short\"><world mjcf=\"" + testing::world_file("office").string() +
                                    "\"/><run duration_s=\"1\"/><video enabled=\"false\"/></scenario>");
  std::vector<std::string> args = {"run", scenario.string(), "--out", dir.string()};
  args.insert(args.end(), flags.begin(), flags.end());
  const CliRun r = report_cli(args);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code;
}

TEST(EpisodeReportFlags, NoReportWritesNoneAndAnUntracedEpisodesReportHasNoTrace) {
  testing::TempDir dir;
  ASSERT_EQ(run_one_second(dir / "no_report", {"--no-report"}), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "no_report/metrics.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "no_report/report.html"));

  ASSERT_EQ(run_one_second(dir / "untraced", {"--trace", "none"}), 0);
  const json data = testing::report_page_data(dir / "untraced/report.html");
  EXPECT_TRUE(data["trace"].is_null());
  EXPECT_FALSE(data["coverage"].empty());
  EXPECT_EQ(report_cli({"report", (dir / "untraced").string()}).code, 0);  // no trace asked, none needed
}

TEST(EpisodeReportFlags, AReportThatCannotBeWrittenIsAWarningNotTheEpisodesFailure) {
  testing::TempDir dir;
  Scenario s = testing::parse("<scenario name=\"t\"><world mjcf=\"../models/mjcf/worlds/office.xml\"/>"
                              "<run duration_s=\"1\" mode=\"lockstep\"/><video enabled=\"false\"/></scenario>");
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.write_report = true;
  o.before_run = [&](robots::PhysicsLoop&) { std::filesystem::create_symlink("/dev/full", dir / "report.tmp.html"); };
  ASSERT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
  const json metrics = json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(metrics["status"], "completed");
  bool warned = false;
  for (const json& w : metrics["warnings"]) {
    warned = warned || w.get<std::string>().starts_with("report.html was not written: " + (dir / "report.html").string());
  }
  EXPECT_TRUE(warned) << metrics["warnings"].dump();
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
}

}  // namespace
}  // namespace experiments
