// Running a sweep: the shard's episodes, N processes at a time, each into its own folder. A stop
// request is forwarded once to every running episode (each then writes what it has, status
// interrupted) and the sweep waits for them; the episodes it did not start are recorded
// interrupted too (not started). --resume later reruns what is not complete.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "episode_folder.hpp"
#include "experiments/sweep.hpp"
#include "process.hpp"
#include "sweep_inputs.hpp"
#include "sweep_progress.hpp"
#include "sweep_records.hpp"

namespace experiments {

namespace {

using Clock = std::chrono::steady_clock;

// Episodes that ignore a forwarded stop this long are killed.
constexpr std::chrono::seconds kStopGrace{30};

struct RunningEpisode {
  pid_t pid = -1;
  const SweepEpisode* episode = nullptr;
};

// sweep.xml of the folder: written if absent; a folder that holds another sweep is refused.
// Shards on a shared file system may write it at once: each writes its own temporary file.
void claim_folder(const Sweep& sweep, const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "sweep.xml";
  const std::string xml = to_xml(sweep);
  if (std::ifstream in{file, std::ios::binary}) {
    std::ostringstream existing;
    existing << in.rdbuf();
    if (existing.str() == xml) return;
    throw ScenarioError(file.string() + ": this folder holds a different sweep (expected the same scenario, seeds, "
                                        "settings and values; choose another --out)");
  }
  const std::filesystem::path temp = dir / ("sweep." + std::to_string(getpid()) + ".tmp.xml");
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << xml;
    if (!out.flush()) throw std::runtime_error(temp.string() + ": cannot write the file");
  }
  std::filesystem::rename(temp, file);
}

// Leftovers of an earlier attempt would otherwise pass for this one's result. The folder is
// marked as an episode folder for the `cera run` that writes there; one that another process
// holds right now is left alone (that run refuses it, and the refusal is this attempt's record).
void clear_episode(const std::filesystem::path& dir) {
  detail::mark_episode_folder(dir);
  if (detail::episode_folder_busy(dir)) return;
  for (const char* name : {detail::kMetricsFile, detail::kExitFile, detail::kLogFile}) std::filesystem::remove(dir / name);
}

}  // namespace

bool has_complete_result(const std::filesystem::path& episode_dir) {
  if (!std::filesystem::exists(episode_dir / detail::kMetricsFile)) return false;
  return detail::is_complete_status(detail::read_record(episode_dir).status);
}

SweepOutcome run_sweep(const Sweep& sweep, const SweepOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("run_sweep: expected at least one job");
  detail::check_sweep_folder(options.out_dir);
  claim_folder(sweep, options.out_dir);
  detail::check_sweep_inputs(sweep, options.out_dir);  // the files its episodes read are those it started with

  const std::vector<SweepEpisode> episodes = expand_grid(sweep);
  SweepOutcome outcome;
  std::vector<const SweepEpisode*> todo;
  for (const SweepEpisode& e : episodes) {
    if (!options.shard.contains(e)) continue;
    ++outcome.episodes;
    if (options.resume && has_complete_result(options.out_dir / e.folder)) {
      ++outcome.skipped;
      continue;
    }
    todo.push_back(&e);
  }

  detail::SweepProgress progress(options.progress, options.tty, todo.size(), outcome.skipped);
  std::vector<RunningEpisode> running;
  std::size_t next = 0;
  std::optional<Clock::time_point> stop_sent;
  bool killed = false;
  bool hurried = false;
  const auto stop_requested = [&] { return options.stop && options.stop->load(); };

  while (true) {
    // a stop: forwarded once; episodes that ignore it are killed after the grace period
    if (stop_requested() && !stop_sent) {
      for (const RunningEpisode& r : running) kill(r.pid, SIGTERM);
      stop_sent = Clock::now();
      outcome.stopped = true;
    }
    if (stop_sent && !hurried && options.hurry && options.hurry->load()) {
      for (const RunningEpisode& r : running) kill(r.pid, SIGTERM);  // their second: skip the video
      hurried = true;
    }
    if (stop_sent && !killed && Clock::now() - *stop_sent > kStopGrace) {
      for (const RunningEpisode& r : running) kill(r.pid, SIGKILL);
      killed = true;
    }

    // reap the episodes that ended
    for (std::size_t i = 0; i < running.size();) {
      const std::optional<detail::ProcessExit> exit = detail::poll_process(running[i].pid);
      if (!exit) {
        ++i;
        continue;
      }
      const std::filesystem::path dir = options.out_dir / running[i].episode->folder;
      detail::write_exit_record(dir, *exit, stop_sent.has_value());
      const detail::EpisodeRecord record = detail::read_record(dir);
      const bool ok = detail::is_complete_status(record.status);
      if (ok) {
        ++outcome.completed;
      } else if (record.status == "interrupted") {
        ++outcome.interrupted;
      } else {
        ++outcome.failed;
      }
      progress.finished(running[i].episode->folder, record.status + (ok || record.message.empty() ? "" : ": " + record.message), ok);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }

    // start episodes up to the job count
    while (!stop_sent && running.size() < static_cast<std::size_t>(options.jobs) && next < todo.size()) {
      const SweepEpisode& e = *todo[next++];
      const std::filesystem::path dir = options.out_dir / e.folder;
      clear_episode(dir);
      running.push_back({detail::start_process(options.program, run_arguments(sweep, e, dir), dir / detail::kLogFile), &e});
    }

    if (running.empty() && (stop_sent || next == todo.size())) break;
    progress.update(running.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // never started: recorded so, unless an earlier attempt left a result there
  for (; next < todo.size(); ++next) {
    ++outcome.interrupted;
    const std::filesystem::path dir = options.out_dir / todo[next]->folder;
    if (detail::read_record(dir).status != "missing") continue;
    detail::mark_episode_folder(dir);
    detail::write_not_started_record(dir);
  }
  progress.done();
  return outcome;
}

}  // namespace experiments
