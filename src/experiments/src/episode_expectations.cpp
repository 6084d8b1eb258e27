#include "episode_expectations.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "scenario_lists.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

double seconds(TimeMs ms) { return static_cast<double>(ms) / 1000.0; }
TimeMs milliseconds(double s) { return static_cast<TimeMs>(std::llround(s * 1000.0)); }

// The string value of `"key":"` in `line` from `from` on, up to `until` ("" if absent).
std::string_view field(std::string_view line, std::string_view key, std::size_t until = std::string_view::npos) {
  const std::string needle = "\"" + std::string(key) + "\":\"";
  const std::size_t at = line.find(needle);
  if (at == std::string_view::npos || at > until) return {};
  const std::size_t start = at + needle.size();
  const std::size_t end = line.find('"', start);
  return end == std::string_view::npos ? std::string_view() : line.substr(start, end - start);
}

// A number bound against the measured value: passed, and how far on the right side.
ExpectationOutcome bounded(const Expectation& x, std::optional<double> measured, double bound, bool at_least,
                           std::string note) {
  ExpectationOutcome o;
  o.expectation = describe(x);
  o.origin = x.origin;
  o.measured = measured;
  o.bound = bound;
  o.note = std::move(note);
  if (measured) {
    o.margin = at_least ? *measured - bound : bound - *measured;
    o.passed = *o.margin >= 0.0;
  }
  return o;
}

ExpectationOutcome check_metric(const Expectation& x, const EpisodeEvidence& e) {
  const std::optional<double> v = metric_value(e.metrics_json, x.path);
  if (!v) return bounded(x, v, x.min ? *x.min : *x.max, x.min.has_value(), x.path + " is null (nothing was measured)");
  // with both bounds, the one nearer to (or crossed by) the value decides
  const bool low_decides = x.min && (!x.max || *v - *x.min <= *x.max - *v);
  return bounded(x, v, low_decides ? *x.min : *x.max, low_decides, x.path + " = " + format_number(*v));
}

ExpectationOutcome check_coverage(const Expectation& x, const EpisodeEvidence& e) {
  const double by = x.by_s.value_or(seconds(e.end_ms));
  std::optional<double> reached;
  for (const CoverageSample& s : e.coverage) {
    if (s.time_s <= by + 1e-9) reached = s.coverage;
  }
  std::string note = "coverage " + (reached ? format_number(*reached) : std::string("not measured")) + " at t = " +
                     format_number(std::min(by, seconds(e.end_ms))) + " s";
  if (by > seconds(e.end_ms) + 1e-9) note += " (the episode ended before t = " + format_number(by) + " s)";
  return bounded(x, reached, x.at_least, true, note);
}

ExpectationOutcome check_bump_reflex(const Expectation& x, const EpisodeEvidence& e) {
  const TimeMs from = milliseconds(x.after_s);
  const TimeMs to = x.before_s ? milliseconds(*x.before_s) : e.end_ms + 1;
  // a press within the bound of the end had no time to be answered
  const TimeMs answerable_until = e.end_ms - static_cast<TimeMs>(std::ceil(x.within_ms));
  std::optional<double> worst;
  int presses = 0;
  std::optional<TimeMs> unanswered;
  for (TimeMs press : e.press_times) {
    if (press < from || press >= to || press > answerable_until) continue;
    ++presses;
    const auto& answered = e.reflexes->answered_press_ms;
    const auto it = std::find(answered.begin(), answered.end(), press);
    if (it == answered.end()) {
      if (!unanswered) unanswered = press;
      continue;
    }
    const double latency = e.reflexes->bump_ms[static_cast<std::size_t>(it - answered.begin())];
    worst = std::max(worst.value_or(latency), latency);
  }
  if (presses == 0) return bounded(x, std::nullopt, x.within_ms, false, "no bumper press in the interval");
  std::string note = std::to_string(presses) + (presses == 1 ? " press" : " presses") + ", slowest answer " +
                     (worst ? format_number(*worst) + " ms" : std::string("none"));
  if (unanswered) {
    note += "; no reflex answered the press at t = " + format_number(seconds(*unanswered)) + " s";
    ExpectationOutcome o = bounded(x, worst, x.within_ms, false, note);
    o.passed = false;
    return o;
  }
  return bounded(x, worst, x.within_ms, false, note);
}

ExpectationOutcome check_post(const Expectation& x, std::optional<TimeMs> first, const EpisodeEvidence& e) {
  const double window = x.within_s.value_or(std::max(0.0, seconds(e.end_ms) - x.after_s));
  if (!first) return bounded(x, std::nullopt, window, false, "no such post after t = " + format_number(x.after_s) + " s");
  const double delay = seconds(*first) - x.after_s;
  return bounded(x, delay, window, false, "the first at t = " + format_number(seconds(*first)) + " s");
}

}  // namespace

PostWatch::PostWatch(const std::vector<Expectation>& expectations) : expectations_(expectations.size()) {
  for (std::size_t i = 0; i < expectations.size(); ++i) {
    const Expectation& x = expectations[i];
    if (x.kind == ExpectationKind::post) patterns_.push_back({i, milliseconds(x.after_s), x.type, x.signal, x.workspace, x.by});
  }
  first_.resize(expectations.size());
}

void PostWatch::observe(std::string_view line) {
  // every line starts {"t":<ms>,"ws":"<name>","ev":"<event>"; a post's "by" and "signal" come
  // before "from" (its data, after it, may hold keys of any name)
  if (patterns_.empty() || line.substr(0, 96).find("\"ev\":\"post\"") == std::string_view::npos) return;
  constexpr std::string_view kTime = "{\"t\":";
  if (!line.starts_with(kTime)) return;
  TimeMs t = 0;
  if (std::from_chars(line.data() + kTime.size(), line.data() + line.size(), t).ec != std::errc()) return;
  const std::size_t from = line.find("\"from\":");
  const std::string_view ws = field(line, "ws"), type = field(line, "type"), signal = field(line, "signal", from),
                         by = field(line, "by", from);
  std::lock_guard lock(mutex_);
  for (const Pattern& p : patterns_) {
    if (first_[p.expectation] || t < p.after_ms) continue;
    if ((p.type.empty() || p.type == type) && (p.signal.empty() || p.signal == signal) &&
        (p.workspace.empty() || p.workspace == ws) && (p.by.empty() || p.by == by)) {
      first_[p.expectation] = t;
    }
  }
}

std::vector<std::optional<TimeMs>> PostWatch::first_matches() const {
  std::lock_guard lock(mutex_);
  return first_;
}

std::vector<ExpectationOutcome> check_expectations(const std::vector<Expectation>& expectations,
                                                   const EpisodeEvidence& evidence) {
  std::vector<ExpectationOutcome> out;
  for (std::size_t i = 0; i < expectations.size(); ++i) {
    const Expectation& x = expectations[i];
    switch (x.kind) {
      case ExpectationKind::metric: out.push_back(check_metric(x, evidence)); break;
      case ExpectationKind::coverage: out.push_back(check_coverage(x, evidence)); break;
      case ExpectationKind::bump_reflex: out.push_back(check_bump_reflex(x, evidence)); break;
      case ExpectationKind::post:
        out.push_back(check_post(x, i < evidence.first_posts.size() ? evidence.first_posts[i] : std::nullopt, evidence));
        break;
    }
  }
  return out;
}

std::string failure_summary(const std::vector<ExpectationOutcome>& outcomes) {
  std::string failed;
  std::size_t count = 0;
  for (const ExpectationOutcome& o : outcomes) {
    if (o.passed) continue;
    ++count;
    failed += std::string(failed.empty() ? "" : "; ") + o.expectation + " (" + o.note +
              (o.margin ? ", off by " + format_number(-*o.margin) : "") + "; " + o.origin + ")";
  }
  if (count == 0) return "";
  return std::to_string(count) + " of " + std::to_string(outcomes.size()) + " expectations failed: " + failed;
}

}  // namespace experiments::detail
