#include "trav_costmap/eval/move_base_navigator.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::eval {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

// SIGINT and SIGTERM set a flag while it lives (the wait loop stops the graph cleanly); the previous
// handlers come back after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string tailOf(const fs::path& file, std::size_t chars = 2500) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() > chars ? "..." + s.substr(s.size() - chars) : s;
}

// A process in a process group of its own (the terminal's Ctrl-C reaches only trav_eval, which
// stops it in order), its stdout and stderr into `log`.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env, const fs::path& log)
      : log_(log) {
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed for " + argv.front());
    if (pid_ == 0) exec(argv, env, log);  // never returns
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool running() {
    if (done_) return false;
    const pid_t r = waitpid(pid_, &status_, WNOHANG);
    done_ = r == pid_ || r < 0;
    return !done_;
  }
  int exitCode() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_); }
  const fs::path& log() const { return log_; }

  // SIGINT (roslaunch then stops its nodes: SIGINT, SIGTERM after 15 s), SIGKILL after `grace_s`.
  void stop(double grace_s = 30.0) {
    if (!running()) return;
    kill(-pid_, SIGINT);
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s));
    while (running() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!running()) return;
    kill(-pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    done_ = true;
  }

 private:
  [[noreturn]] static void exec(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                                const fs::path& log) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "trav_eval: cannot run %s\n", args[0]);
    _exit(127);
  }
  pid_t pid_ = -1;
  int status_ = 0;
  bool done_ = false;
  fs::path log_;
};

// A TCP port nobody listens on now (the kernel's choice), for a ROS master of our own.
int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = s >= 0 && bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  if (s >= 0) close(s);
  if (!ok) throw std::runtime_error("no free TCP port for a ROS master");
  return ntohs(a.sin_port);
}

bool onPath(const std::string& program) {
  std::stringstream path(std::getenv("PATH") ? std::getenv("PATH") : "");
  std::string dir;
  while (std::getline(path, dir, ':'))
    if (!dir.empty() && access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

// Runs a shell command; its exit status, stdout and stderr together in `output`.
int runCapturing(const std::string& command, std::string& output) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string classList(const ClassMask& mask) {
  std::string out = "[";
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) out += (out.size() > 1 ? "," : "") + std::string(semanticClass(std::uint32_t(i)).name);
  return out + "]";
}

// Complete lines appended to `file` since `offset` (which moves past them).
std::vector<std::string> newLines(const fs::path& file, std::streamoff& offset) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  if (!in) return lines;
  in.seekg(offset);
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline yet: the client is still writing it
    offset += std::streamoff(line.size() + 1);
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

double wallBudget(const std::vector<Trial>& trials, const NavigationConfig& nav, double rtf) {
  double simulated = 0.0;
  for (const Trial& t : trials) simulated += trialTimeout(t, nav) + 5.0;
  return 300.0 + 3.0 * simulated / std::clamp(rtf, 0.1, 1.0);
}

}  // namespace

void requireMoveBaseStack(const std::string& source_dir) {
  std::string problems;
  if (!onPath("roslaunch"))
    problems += "roslaunch is not on PATH: ROS 1 is not installed, or its setup.bash is not sourced.\n";
  std::string out;
  const std::string check = "/usr/bin/python3 '" + source_dir + "/tools/check_navigation_stack.py'";
  if (runCapturing(check, out) != 0) problems += out.empty() ? check + " failed\n" : out;
  if (problems.empty()) return;
  throw std::runtime_error("--navigator move_base cannot run:\n" + problems +
                           "See launch_docs/navigation.md (\"What needs the ROS navigation stack\"); "
                           "--navigator internal needs none of it.");
}

std::vector<std::string> moveBaseLaunchArgs(const EvalMethod& method) {
  if (method.oracle) return {"method:=oracle"};  // oracle_grid_node: the ground truth, no prediction
  std::vector<std::string> args = {"method:=" + method.config.method};
  if (!method.node_config.empty()) args.push_back("node_params:=" + method.node_config);
  if (method.config.method == "network") args.push_back("weights_path:=" + method.config.weights_path);
  args.push_back("impassable_classes:=" + classList(method.config.lethal_classes));
  args.push_back(std::string("safety_net:=") + (method.safety_net ? "true" : "false"));
  if (method.config.method == "network")
    args.push_back("sparse_patch_traversability:=" + std::to_string(method.config.sparse_patch_traversability));
  if (!method.segmenter_weights.empty()) args.push_back("segmenter_weights:=" + method.segmenter_weights);
  return args;
}

namespace {

// Reads the client's records as they arrive, until it exits; throws when the graph or the client fails.
class RecordWatch {
 public:
  RecordWatch(fs::path records, const std::vector<Trial>& trials, const sim::GroundTruthGrid& gt,
              const RiskCalibration& calibration, std::string method)
      : records_(std::move(records)), trials_(trials), gt_(gt), calibration_(calibration),
        method_(std::move(method)), got_(trials.size()) {}

  void wait(Child& graph, Child& client, Clock::time_point deadline, const std::string& where,
            const std::function<void(const MoveBaseTrial&)>& on_trial,
            const std::function<void(const std::string&)>& on_wait) {
    while (client.running()) {
      if (g_interrupted) throw std::runtime_error("interrupted; the ROS graph was stopped");
      consume(on_trial);
      if (!graph.running())
        throw std::runtime_error("roslaunch exited with " + std::to_string(graph.exitCode()) + where + ":\n" +
                                 tailOf(graph.log()));
      if (Clock::now() > deadline) throw std::runtime_error("the move_base trials took too long" + where);
      on_wait(received_ == 0                ? "waiting for the ROS graph and trial 1"
              : received_ < trials_.size() ? "trial " + std::to_string(received_ + 1) + " running"
                                           : "stopping the ROS graph");
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    consume(on_trial);
    if (client.exitCode() != 0 || received_ != trials_.size()) {
      throw std::runtime_error("the trial client exited with " + std::to_string(client.exitCode()) + " after " +
                               std::to_string(received_) + " of " + std::to_string(trials_.size()) + " trials" +
                               where + ":\n" + tailOf(client.log()) + "\nroslaunch:\n" + tailOf(graph.log(), 1500));
    }
  }

  std::vector<MoveBaseTrial> take() {
    std::vector<MoveBaseTrial> out;
    for (auto& t : got_) out.push_back(std::move(*t));
    return out;
  }

 private:
  void consume(const std::function<void(const MoveBaseTrial&)>& on_trial) {
    for (const std::string& line : newLines(records_, offset_)) {
      MoveBaseTrial t = parseMoveBaseRecord(line, trials_, gt_, calibration_, method_);
      if (!got_[t.index]) ++received_;
      on_trial(t);
      got_[t.index] = std::move(t);
    }
  }
  fs::path records_;
  const std::vector<Trial>& trials_;
  const sim::GroundTruthGrid& gt_;
  const RiskCalibration& calibration_;
  std::string method_;
  std::vector<std::optional<MoveBaseTrial>> got_;
  std::size_t received_ = 0;
  std::streamoff offset_ = 0;
};

std::vector<std::string> roslaunchCommand(const std::string& scene, std::uint64_t seed, const EvalMethod& method,
                                          const MoveBaseRun& run, const std::string& port) {
  std::vector<std::string> launch = {"roslaunch", "-p", port, run.source_dir + "/launch_docs/launch/eval_move_base.launch",
                                     "scene:=" + scene, "seed:=" + std::to_string(seed),
                                     "real_time_factor:=" + std::to_string(run.real_time_factor),
                                     "prediction_threads:=" + std::to_string(run.prediction_threads)};
  for (const auto& a : moveBaseLaunchArgs(method)) launch.push_back(a);
  if (!run.move_base_params.empty()) launch.push_back("move_base_params:=" + run.move_base_params);
  return launch;
}

}  // namespace

std::vector<MoveBaseTrial> runMoveBaseTrials(const std::string& scene, std::uint64_t seed,
                                             const std::vector<Trial>& trials, const EvalMethod& method,
                                             const NavigationConfig& nav, const sim::GroundTruthGrid& gt,
                                             const RiskCalibration& calibration, const MoveBaseRun& run,
                                             const std::function<void(const MoveBaseTrial&)>& on_trial,
                                             const std::function<void(const std::string&)>& on_wait) {
  fs::create_directories(run.work_dir);
  const fs::path requests = run.work_dir / "trials.json", records = run.work_dir / "records.jsonl";
  std::ofstream(requests) << moveBaseTrialRequests(trials, nav) << "\n";
  for (const char* f : {"records.jsonl", "roslaunch.log", "client.log"}) fs::remove(run.work_dir / f);
  const std::string port = std::to_string(freePort());
  const std::map<std::string, std::string> env = {{"ROS_MASTER_URI", "http://127.0.0.1:" + port},
                                                  {"ROS_LOG_DIR", (run.work_dir / "ros_log").string()},
                                                  {"PYTHONUNBUFFERED", "1"}};
  InterruptGuard interrupt_guard;
  Child graph(roslaunchCommand(scene, seed, method, run, port), env, run.work_dir / "roslaunch.log");
  Child client({"/usr/bin/python3", run.source_dir + "/tools/trav_eval_move_base.py", "--trials", requests.string(),
                "--out", records.string()},
               env, run.work_dir / "client.log");
  RecordWatch watch(records, trials, gt, calibration, method.name);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(wallBudget(trials, nav, run.real_time_factor)));
  watch.wait(graph, client, deadline, " (logs in " + run.work_dir.string() + ")", on_trial, on_wait);
  graph.stop();
  return watch.take();
}

}  // namespace trav_costmap::eval
