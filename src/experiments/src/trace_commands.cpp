#include "trace_commands.hpp"

#include <charconv>
#include <limits>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "experiments/mcap_export.hpp"
#include "tracing/competition.hpp"
#include "tracing/provenance.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments::detail {

namespace {

constexpr int kBadInput = 2;
constexpr int kFailed = 3;

const char* const kTraceUsage =
    "usage: cera trace DIR --at T            the competition nearest T s in each workspace\n"
    "       cera trace DIR --why ID          the provenance tree of item ID\n"
    "       cera trace DIR --type TYPE [--from T0] [--to T1]\n"
    "                                        the lines of event or item type TYPE, T0 <= t <= T1 s\n";
const char* const kExportUsage = "usage: cera export DIR --mcap OUT.mcap\n";

struct Usage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Seconds, as given on the command line, to whole ms.
tracing::TimeMs seconds(const std::string& flag, const std::string& text) {
  double s = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), s);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(s) || std::fabs(s) > 1e12) {
    throw Usage(flag + ": expected simulated seconds, got '" + text + "'");
  }
  return static_cast<tracing::TimeMs>(std::llround(s * 1000.0));
}

std::uint64_t item_id(const std::string& text) {
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size()) throw Usage("--why: expected an item id, got '" + text + "'");
  return id;
}

struct TraceQuery {
  std::string dir;
  std::optional<tracing::TimeMs> at, from, to;
  std::optional<std::uint64_t> why;
  std::optional<std::string> type;
};

TraceQuery parse_trace(const std::vector<std::string>& args) {
  TraceQuery q;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw Usage(a + ": expected a value");
      return args[++i];
    };
    if (a == "--at") q.at = seconds(a, value());
    else if (a == "--why") q.why = item_id(value());
    else if (a == "--type") q.type = value();
    else if (a == "--from") q.from = seconds(a, value());
    else if (a == "--to") q.to = seconds(a, value());
    else if (a.starts_with("-")) throw Usage("trace: unknown option '" + a + "'");
    else if (!q.dir.empty()) throw Usage("trace: more than one folder given ('" + q.dir + "', '" + a + "')");
    else q.dir = a;
  }
  if (q.dir.empty()) throw Usage("trace: expected an episode folder");
  if (q.at.has_value() + q.why.has_value() + q.type.has_value() != 1) throw Usage("trace: expected one of --at, --why, --type");
  if ((q.from || q.to) && !q.type) throw Usage("trace: --from and --to go with --type");
  if (q.from && q.to && *q.from > *q.to) throw Usage("trace: --from must not be after --to");
  return q;
}

}  // namespace

int run_trace_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    const TraceQuery q = parse_trace(args);
    const tracing::TraceReader trace(q.dir);
    if (q.at) {
      const std::vector<tracing::Competition> found = tracing::competitions_nearest(trace, *q.at);
      if (found.empty()) out << "no competition records in " << trace.trace_path().string() << " (traced below the standard level?)\n";
      for (const tracing::Competition& c : found) out << tracing::format_competition(c);
    } else if (q.why) {
      const tracing::ProvenanceNode root = tracing::provenance(trace, *q.why);
      if (!root.found) throw tracing::TraceError(trace.trace_path().string() + ": no post of item " + std::to_string(*q.why));
      out << tracing::format_provenance(root);
    } else {
      const tracing::TimeMs from = q.from.value_or(std::numeric_limits<tracing::TimeMs>::min());
      const tracing::TimeMs to = q.to.value_or(std::numeric_limits<tracing::TimeMs>::max());
      trace.scan(from, to, [&](std::string_view line, const tracing::LineHead& h) {
        if (h.ev == *q.type || tracing::item_type(line, h) == *q.type) out << line << '\n';
        return static_cast<bool>(out);
      });
    }
    return 0;
  } catch (const Usage& e) {
    err << "cera: " << e.what() << "\n" << kTraceUsage;
    return kBadInput;
  } catch (const tracing::TraceError& e) {
    err << "cera: " << e.what() << "\n";
    return kBadInput;
  }
}

int run_export_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string dir, mcap;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--mcap") {
        if (i + 1 >= args.size()) throw Usage("--mcap: expected an output file");
        mcap = args[++i];
      } else if (args[i].starts_with("-")) {
        throw Usage("export: unknown option '" + args[i] + "'");
      } else if (!dir.empty()) {
        throw Usage("export: more than one folder given ('" + dir + "', '" + args[i] + "')");
      } else {
        dir = args[i];
      }
    }
    if (dir.empty() || mcap.empty()) throw Usage("export: expected an episode folder and --mcap OUT.mcap");
    const std::map<std::string, std::uint64_t> counts = export_mcap(dir, mcap);
    std::uint64_t total = 0;
    for (const auto& [topic, n] : counts) total += n;
    out << mcap << ": " << total << " messages on " << counts.size() << " channels";
    for (const auto& [topic, n] : counts) out << (topic == counts.begin()->first ? " (" : ", ") << topic << " " << n;
    out << ")\n";
    return 0;
  } catch (const Usage& e) {
    err << "cera: " << e.what() << "\n" << kExportUsage;
    return kBadInput;
  } catch (const tracing::TraceError& e) {
    err << "cera: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "cera: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace experiments::detail
