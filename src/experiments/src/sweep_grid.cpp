// The sweep's grid: its episodes in a fixed order, their folder names, their `cera run`
// arguments, and shards of it.
#include <charconv>
#include <limits>
#include <stdexcept>

#include "experiments/sweep.hpp"

namespace experiments {

namespace {

// A value as a piece of a folder name: a file is named by its stem, and anything but letters,
// digits and ".+-" becomes '_'.
std::string folder_piece(const std::string& path, const std::string& value) {
  const std::string text = path.starts_with("world.") ? std::filesystem::path(value).stem().string() : value;
  std::string piece;
  for (char c : text) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                       c == '+' || c == '-';
    piece += plain ? c : '_';
  }
  return piece;
}

std::size_t condition_count(const Sweep& sweep) {
  std::size_t n = 1;
  for (const SweepParameter& p : sweep.varied) {
    if (p.values.empty()) return 0;
    if (n > std::numeric_limits<std::size_t>::max() / p.values.size()) return std::numeric_limits<std::size_t>::max();
    n *= p.values.size();
  }
  return n;
}

}  // namespace

std::size_t episode_count(const Sweep& sweep) {
  const std::size_t conditions = condition_count(sweep);
  if (sweep.seeds.empty() || conditions == 0) return 0;
  if (conditions > std::numeric_limits<std::size_t>::max() / sweep.seeds.size()) return std::numeric_limits<std::size_t>::max();
  return conditions * sweep.seeds.size();
}

std::vector<SweepEpisode> expand_grid(const Sweep& sweep) {
  const std::size_t total = episode_count(sweep);
  if (total > kMaxSweepEpisodes) {
    throw ScenarioError(sweep.source + ": the sweep has more than " + std::to_string(kMaxSweepEpisodes) + " episodes");
  }
  const std::size_t digits = std::to_string(total == 0 ? 0 : total - 1).size();
  std::vector<SweepEpisode> episodes;
  episodes.reserve(total);
  const std::size_t conditions = condition_count(sweep);
  for (std::size_t c = 0; c < conditions; ++c) {
    // the condition's values: its index in mixed radix, the last varied parameter fastest
    std::vector<std::string> values(sweep.varied.size());
    std::size_t rest = c;
    for (std::size_t k = sweep.varied.size(); k-- > 0;) {
      const std::vector<std::string>& choices = sweep.varied[k].values;
      values[k] = choices[rest % choices.size()];
      rest /= choices.size();
    }
    for (std::uint64_t seed : sweep.seeds) {
      SweepEpisode e{episodes.size(), c, values, seed, {}};
      std::string index = std::to_string(e.index);
      e.folder = std::string(digits - index.size(), '0') + index;
      for (std::size_t k = 0; k < values.size(); ++k) {
        e.folder += "_" + sweep.varied[k].path + "=" + folder_piece(sweep.varied[k].path, values[k]);
      }
      e.folder += "_seed" + std::to_string(seed);
      episodes.push_back(std::move(e));
    }
  }
  return episodes;
}

std::vector<std::string> run_arguments(const Sweep& sweep, const SweepEpisode& episode,
                                       const std::filesystem::path& episode_dir) {
  std::vector<std::string> args{"run", sweep.scenario.string(), "--out", episode_dir.string()};
  for (const ParameterOverride& o : sweep.fixed) {
    args.push_back("--set");
    args.push_back(o.path + "=" + o.value);
  }
  for (std::size_t k = 0; k < sweep.varied.size(); ++k) {
    args.push_back("--set");
    args.push_back(sweep.varied[k].path + "=" + episode.values[k]);
  }
  args.push_back("--seed");
  args.push_back(std::to_string(episode.seed));
  return args;
}

Shard parse_shard(std::string_view text) {
  const auto number = [&](std::string_view part) {
    std::size_t v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size()) {
      throw std::invalid_argument("expected K/N with 1 <= K <= N, got '" + std::string(text) + "'");
    }
    return v;
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) throw std::invalid_argument("expected K/N with 1 <= K <= N, got '" + std::string(text) + "'");
  const Shard shard{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("expected K/N with 1 <= K <= N, got '" + std::string(text) + "'");
  }
  return shard;
}

}  // namespace experiments
