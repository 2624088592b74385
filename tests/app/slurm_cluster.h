// A single-node Slurm cluster of one test's own (Debian's slurm-wlm and
// munge): munged on its own key and socket, slurmctld and slurmd on ports the
// kernel picks, every file in a temporary folder. A system Slurm (/etc/slurm,
// /etc/munge, its ports) is neither used nor disturbed: the client tools see
// this cluster through SLURM_CONF.
//
// The daemons are the test's children (-D, -F) and get SIGTERM if the test
// process dies (PR_SET_PDEATHSIG); the test process is the subreaper of what
// they start, so Stop() (also run by the destructor) cancels the jobs, stops
// the daemons and kills any job process left, each by its id.
#pragma once

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/app/run_evacsim.h"
#include "tests/temp_dir.h"

namespace evacsim::testing {

class SlurmCluster {
 public:
  static constexpr const char* kNode = "evacsim";
  static constexpr int kCpus = 2;  // configured, whatever the machine has

  SlurmCluster() = default;
  ~SlurmCluster() { Stop(); }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // Why a cluster cannot be started here, or "" if it can.
  static std::string WhyNot() {
    std::string missing;
    for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo",
                             "scontrol", "scancel", "timeout"}) {
      if (Find(tool).empty()) missing += std::string(missing.empty() ? "" : ", ") + tool;
    }
    if (!missing.empty()) {
      return "needs Slurm (Debian's slurm-wlm and munge; setup.sh test installs them): no " +
             missing + " on PATH or in /usr/sbin";
    }
    if (::geteuid() != 0) return "needs root: slurmd starts each job as its user";
    return "";
  }

  const std::filesystem::path& dir() const { return dir_.path(); }

  // Starts munged, slurmctld and slurmd and waits (at most `wait_s`) until
  // the node is idle. On failure, returns what went wrong with the logs.
  std::string Start(double wait_s = 60) {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    ::chmod(dir().c_str(), 0711);  // munged: the socket's folders open to all
    const std::filesystem::path key = dir() / "munge.key";
    {
      std::ifstream random("/dev/urandom", std::ios::binary);
      std::string bytes(1024, '\0');
      random.read(bytes.data(), std::streamsize(bytes.size()));
      std::ofstream(key, std::ios::binary) << bytes;
      ::chmod(key.c_str(), 0600);
    }
    const std::filesystem::path socket = dir() / "munge.socket";
    munged_ = Spawn("munged", {"-F", "--key-file=" + key.string(), "--socket=" + socket.string(),
                               "--pid-file=" + (dir() / "munged.pid").string(),
                               "--log-file=" + (dir() / "munged.log").string(),
                               "--seed-file=" + (dir() / "munged.seed").string()});
    WaitFor([&] { return std::filesystem::exists(socket) || !Alive(munged_); }, 10);
    if (!std::filesystem::exists(socket)) {
      return "munged did not open its socket in 10 s" + Logs();
    }

    int ctld_port = 0, slurmd_port = 0;
    if (!FreePorts(&ctld_port, &slurmd_port)) return "found no free TCP port";
    std::filesystem::create_directories(dir() / "state");
    std::filesystem::create_directories(dir() / "spool");
    const std::string d = dir().string();
    const std::string host = ShortHostname();
    const std::vector<std::string> settings = {
        "ClusterName=evacsim",
        "SlurmctldHost=" + host + "(127.0.0.1)",
        "SlurmctldPort=" + std::to_string(ctld_port),
        "SlurmdPort=" + std::to_string(slurmd_port),
        "SlurmUser=root",
        "SlurmdUser=root",
        "AuthType=auth/munge",
        "CredType=cred/munge",
        "AuthInfo=socket=" + socket.string(),
        "ProctrackType=proctrack/linuxproc",
        "TaskPlugin=task/none",
        "JobAcctGatherType=jobacct_gather/none",
        "AccountingStorageType=accounting_storage/none",
        "JobCompType=jobcomp/none",
        "MpiDefault=none",
        "SwitchType=switch/none",
        "MailProg=/bin/true",
        "SelectType=select/cons_tres",
        "SelectTypeParameters=CR_CPU",        // memory is not consumed: jobs share the node
        "SlurmdParameters=config_overrides",  // the node as configured here
        "ReturnToService=2",
        "StateSaveLocation=" + d + "/state",
        "SlurmdSpoolDir=" + d + "/spool",
        "SlurmctldPidFile=" + d + "/slurmctld.pid",
        "SlurmdPidFile=" + d + "/slurmd.pid",
        "SlurmctldLogFile=" + d + "/slurmctld.log",
        "SlurmdLogFile=" + d + "/slurmd.log",
        std::string("NodeName=") + kNode + " NodeHostname=" + host +
            " NodeAddr=127.0.0.1 CPUs=" + std::to_string(kCpus) + " RealMemory=1000 State=UNKNOWN",
        std::string("PartitionName=main Nodes=") + kNode + " Default=YES MaxTime=INFINITE State=UP",
    };
    std::string text;
    for (const std::string& line : settings) text += line + "\n";
    conf_ = dir() / "slurm.conf";
    WriteText(conf_, text);

    // The client tools (and the jobs, which get the submitting environment)
    // see this cluster, whatever the caller's Slurm variables say.
    for (char** e = environ; *e != nullptr;) {
      const std::string entry = *e;
      if (entry.rfind("SLURM_", 0) == 0 || entry.rfind("SBATCH_", 0) == 0) {
        ::unsetenv(entry.substr(0, entry.find('=')).c_str());
      } else {
        ++e;
      }
    }
    ::setenv("SLURM_CONF", conf_.c_str(), 1);

    slurmctld_ = Spawn("slurmctld", {"-D", "-f", conf_.string()});
    slurmd_ = Spawn("slurmd", {"-D", "-N", kNode, "-f", conf_.string()});
    std::string state;
    if (!WaitFor(
            [&] {
              if (!Alive(munged_) || !Alive(slurmctld_) || !Alive(slurmd_)) return true;
              const Output o =
                  RunCommand(std::string("timeout 10 sinfo -h -N -n ") + kNode + " -o %T");
              state = o.out;
              return state == "idle\n";
            },
            wait_s) ||
        state != "idle\n") {
      return "the node is not idle after " + std::to_string(int(wait_s)) + " s (sinfo: '" + state +
             "')" + Logs();
    }
    return "";
  }

  // Cancels every job, stops the daemons (SIGTERM, then SIGKILL after 10 s)
  // and kills the job processes left, which are the test process's children.
  void Stop() {
    if (slurmctld_ && Alive(slurmctld_)) {
      RunCommand("timeout 10 scancel --user=root");
      WaitFor([] { return RunCommand("timeout 10 squeue -h -o %i").out.empty(); }, 20);
    }
    for (std::optional<pid_t>* daemon : {&slurmd_, &slurmctld_, &munged_}) {
      if (*daemon) End(**daemon);
      daemon->reset();
    }
    // Job steps that outlived slurmd, and what they started.
    for (int round = 0; round < 50; ++round) {
      const std::vector<pid_t> left = Children();
      if (left.empty()) break;
      for (pid_t pid : left) End(pid, 0);
    }
    if (!conf_.empty()) ::unsetenv("SLURM_CONF");
    conf_.clear();
  }

  // The daemons' logs, for a failure message.
  std::string Logs() const {
    std::string text;
    for (const char* name : {"munged.out", "munged.log", "slurmctld.out", "slurmctld.log",
                             "slurmd.out", "slurmd.log"}) {
      const std::string log = ReadText(dir() / name);
      if (!log.empty()) text += "\n--- " + std::string(name) + "\n" + Tail(log, 3000);
    }
    return text;
  }

  static std::string Tail(const std::string& text, size_t chars) {
    return text.size() <= chars ? text : "..." + text.substr(text.size() - chars);
  }

  // Calls done() every 0.25 s until it is true or `seconds` have passed.
  template <typename Done>
  static bool WaitFor(Done done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (true) {
      if (done()) return true;
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }

 private:
  static std::string Find(const std::string& tool) {
    std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    path += ":/usr/sbin:/sbin:/usr/bin:/bin";
    size_t from = 0;
    while (from <= path.size()) {
      const size_t to = std::min(path.find(':', from), path.size());
      const std::filesystem::path candidate =
          std::filesystem::path(path.substr(from, to - from)) / tool;
      if (to > from && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      from = to + 1;
    }
    return "";
  }

  static std::string ShortHostname() {
    char name[256] = {};
    ::gethostname(name, sizeof name - 1);
    std::string host = name;
    return host.substr(0, host.find('.'));
  }

  // Two distinct TCP ports free on every address.
  static bool FreePorts(int* a, int* b) {
    int fds[2] = {-1, -1}, ports[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      fds[i] = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_addr.s_addr = htonl(INADDR_ANY);
      socklen_t length = sizeof address;
      if (fds[i] < 0 || ::bind(fds[i], reinterpret_cast<sockaddr*>(&address), length) != 0 ||
          ::getsockname(fds[i], reinterpret_cast<sockaddr*>(&address), &length) != 0) {
        break;
      }
      ports[i] = ntohs(address.sin_port);
    }
    for (int fd : fds) {
      if (fd >= 0) ::close(fd);
    }
    *a = ports[0];
    *b = ports[1];
    return ports[0] > 0 && ports[1] > 0;
  }

  // Starts `tool args...` as a child whose stdout and stderr go to
  // DIR/tool.out and which gets SIGTERM when the test process ends.
  pid_t Spawn(const std::string& tool, const std::vector<std::string>& args) {
    const std::string program = Find(tool);
    std::vector<std::string> words = {program};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const int log = ::open((dir() / (tool + ".out")).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      ::dup2(log, STDOUT_FILENO);
      ::dup2(log, STDERR_FILENO);
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(log);
    return pid;
  }

  static bool Alive(const std::optional<pid_t>& pid) {
    return pid && ::waitpid(*pid, nullptr, WNOHANG) == 0;
  }

  // SIGTERM, then SIGKILL after `grace_s`; reaps the child.
  static void End(pid_t pid, double grace_s = 10) {
    if (::waitpid(pid, nullptr, WNOHANG) != 0) return;  // ended (and reaped) already
    ::kill(pid, grace_s > 0 ? SIGTERM : SIGKILL);
    if (!WaitFor([&] { return ::waitpid(pid, nullptr, WNOHANG) != 0; }, grace_s)) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }

  // The test process's children, from /proc.
  static std::vector<pid_t> Children() {
    std::vector<pid_t> children;
    const pid_t self = ::getpid();
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream stat(entry.path() / "stat");
      std::string line;
      std::getline(stat, line);
      const size_t paren = line.rfind(')');
      if (paren == std::string::npos) continue;
      char state = 0;
      int ppid = 0;
      if (std::sscanf(line.c_str() + paren + 1, " %c %d", &state, &ppid) == 2 && ppid == self) {
        children.push_back(pid_t(std::stoi(name)));
      }
    }
    return children;
  }

  TempDir dir_;
  std::filesystem::path conf_;
  std::optional<pid_t> munged_, slurmctld_, slurmd_;
};

}  // namespace evacsim::testing
