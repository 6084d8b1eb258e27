#pragma once
// Helpers shared by the experiments tests: the repository's folders, a fresh folder per test,
// file reading, inline scenarios and (in the targets that define CERA_BINARY) the cera program
// started as users run it.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zstd.h>

#include "experiments/cli.hpp"
#include "experiments/scenario.hpp"

namespace experiments::testing {

inline std::filesystem::path source_dir() { return CERA_SOURCE_DIR; }
inline std::filesystem::path world_file(const std::string& name) {
  return source_dir() / "models/mjcf/worlds" / (name + ".xml");
}
// The built-in models' names as an unknown model's message lists them: "curiosity, frontier, ...".
inline std::string known_models() {
  std::string known;
  for (const cera::ModelInfo* m : cera::ModelRegistry::builtin().list()) known += (known.empty() ? "" : ", ") + m->name;
  return known;
}

class TempDir {
 public:
  // Named after the running test.
  TempDir() : TempDir(current_test_name()) {}
  explicit TempDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() / ("cera_experiments_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static std::string current_test_name() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    return std::string(test->test_suite_name()) + "_" + test->name();
  }
  std::filesystem::path path_;
};

// Waits (polling) until `path` exists, at most `timeout`; true if it does.
inline bool wait_for_file(const std::filesystem::path& path, std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The data inside a report page (report.html's <script type="application/json" id="report-data">).
inline nlohmann::json report_page_data(const std::filesystem::path& page) {
  const std::string html = read_file(page);
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) {
    ADD_FAILURE() << page << ": no report data";
    return nlohmann::json();
  }
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

// An episode folder's trace, every line, as `zstdcat trace.jsonl.zst` prints it (frame after
// frame, without the index), or trace.jsonl as it is when that is what the folder has.
inline std::string read_trace(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / "trace.jsonl.zst")) return read_file(dir / "trace.jsonl");
  const std::string in = read_file(dir / "trace.jsonl.zst");
  ZSTD_DStream* d = ZSTD_createDStream();
  std::string out, buf(ZSTD_DStreamOutSize(), '\0');
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  while (input.pos < input.size) {
    ZSTD_outBuffer output{buf.data(), buf.size(), 0};
    const std::size_t r = ZSTD_decompressStream(d, &output, &input);
    if (ZSTD_isError(r)) {
      ADD_FAILURE() << dir << "/trace.jsonl.zst: " << ZSTD_getErrorName(r);
      break;
    }
    out.append(buf.data(), output.pos);
  }
  ZSTD_freeDStream(d);
  return out;
}

// The cera program's run_cli() in this process, its exit code and what it printed.
struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};
inline CliRun run_cli_captured(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.code = run_cli(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The message of the ScenarioError that `f` throws ("" if it throws none).
template <class F>
std::string scenario_error(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// A scenario text parsed as "test.xml" in the repository's scenarios folder.
inline Scenario parse(const std::string& xml) {
  return parse_scenario(xml, "test.xml", source_dir() / "scenarios");
}

#ifdef CERA_BINARY
// A cera program started by a test.
struct CeraProcess {
  pid_t pid = -1;
  std::filesystem::path out;  // its stdout
  std::filesystem::path err;  // its stderr

  // Waits for the exit and returns the exit code (-signal if killed; 127 if it never started).
  int wait() const {
    if (pid < 0) return 127;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) return 127;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
};

// Starts `program` with `args`, its stdout and stderr into the files `out` and `err`
// (truncated), with the `env` entries ("NAME=value") ahead of the test's environment.
inline CeraProcess start_program(const std::filesystem::path& program, const std::vector<std::string>& args,
                                 const std::filesystem::path& out, const std::filesystem::path& err,
                                 const std::vector<std::string>& env = {}) {
  CeraProcess p{-1, out, err};
  std::vector<std::string> argv_strings{program.string()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings = env;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&p.pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << program << ": " << std::strerror(rc);
    p.pid = -1;
  }
  return p;
}

// The cera binary (CERA_BINARY) started so.
inline CeraProcess start_cera(const std::vector<std::string>& args, const std::filesystem::path& out,
                              const std::filesystem::path& err, const std::vector<std::string>& env = {}) {
  return start_program(CERA_BINARY, args, out, err, env);
}
#endif

}  // namespace experiments::testing
