/// @file workers.cpp
/// Worker processes: fork, one task pipe and one result pipe per worker. The parent writes a
/// task index ("123\n"); the worker answers with one JSON line {"task": i, "results": [...]}.
/// Dispatch is dynamic (the next task goes to the first free worker) in the order of `tasks`
/// after sorting by cost, longest first. Never threads: Ipopt's MUMPS is not thread-safe.
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>

#include "motomu/harness/runner.hpp"

namespace motomu::harness {

namespace {

using nlohmann::json;

std::vector<CaseResult> failedResults(const std::vector<CaseSpec>& cases,
                                      const std::vector<int>& ids, const std::string& message,
                                      const RunInfo* info = nullptr) {
  std::vector<CaseResult> out;
  for (int id : ids) {
    CaseResult r;
    r.id = id;
    r.estimator = info ? info->estimator_names[cases[id].estimator] : "";
    r.ok = false;
    r.message = message;
    out.push_back(r);
  }
  return out;
}

std::vector<CaseResult> runOne(const std::vector<CaseSpec>& cases, const Task& task,
                               const TaskFunction& fn) {
  std::vector<CaseSpec> specs;
  for (int id : task.case_ids) specs.push_back(cases[id]);
  try {
    std::vector<CaseResult> r = fn(specs);
    if (r.size() != specs.size()) throw std::logic_error("task returned a wrong result count");
    return r;
  } catch (const RunCancelled&) {
    throw;  // the run stops; not a failed case
  } catch (const std::exception& e) {
    return failedResults(cases, task.case_ids, std::string("task failed: ") + e.what());
  }
}

bool writeAll(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = write(fd, s.data() + done, s.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

struct Worker {
  pid_t pid = -1;
  int task_fd = -1;    ///< parent writes task indices
  int result_fd = -1;  ///< parent reads result lines
  std::string buffer;
  int task = -1;  ///< task in flight, -1 if idle
};

/// Pids of the live workers, for the signal handler (async-signal-safe: a fixed array of
/// atomics read by the handler, written only by the parent's main thread).
constexpr int kMaxWorkers = 1024;
volatile sig_atomic_t g_worker_pids[kMaxWorkers];
volatile sig_atomic_t g_worker_count = 0;

/// SIGINT/SIGTERM/SIGHUP in the parent: forward the signal to every worker, then die of it
/// with the default action (the caller sees the usual exit status of the signal).
void forwardToWorkers(int sig) {
  for (int i = 0; i < g_worker_count; ++i) {
    if (g_worker_pids[i] > 0) kill(static_cast<pid_t>(g_worker_pids[i]), sig);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

constexpr int kForwardedSignals[] = {SIGINT, SIGTERM, SIGHUP};

/// The worker's loop: read task indices from `in`, answer on `out`, until EOF.
[[noreturn]] void workerMain(int in, int out, const std::vector<CaseSpec>& cases,
                             const std::vector<Task>& tasks, const TaskFunction& fn) {
  std::string buf;
  char chunk[256];
  for (;;) {
    std::size_t nl;
    while ((nl = buf.find('\n')) == std::string::npos) {
      const ssize_t n = read(in, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) _exit(0);
      buf.append(chunk, static_cast<std::size_t>(n));
    }
    const int index = std::stoi(buf.substr(0, nl));
    buf.erase(0, nl + 1);
    const std::vector<CaseResult> results = runOne(cases, tasks[index], fn);
    json line = {{"task", index}, {"results", json::array()}};
    for (const auto& r : results) line["results"].push_back(toJson(r));
    if (!writeAll(out, line.dump() + "\n")) _exit(3);
  }
}

/// The parent's side of the worker processes while runTasks runs: the signal dispositions it
/// changed are restored, and every worker still alive is killed (SIGKILL) and reaped, on any
/// way out (normal end: none is alive; RunCancelled or another exception: all of them).
class WorkerPool {
 public:
  explicit WorkerPool(bool forward_signals) : forward_signals_(forward_signals) {
    // A worker that died must not kill us with SIGPIPE when we write its next task.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe_);
    g_worker_count = 0;
    if (!forward_signals_) return;
    // A signal to the parent alone (kill PID, a batch system's SIGTERM) must not leave the
    // workers computing: forward it. SIGKILL cannot be caught: the workers get
    // PR_SET_PDEATHSIG instead.
    struct sigaction forward {};
    forward.sa_handler = forwardToWorkers;
    sigemptyset(&forward.sa_mask);
    for (int i = 0; i < 3; ++i) sigaction(kForwardedSignals[i], &forward, &old_forwarded_[i]);
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool() {
    for (Worker& w : workers) {
      if (w.task_fd >= 0) close(w.task_fd);
      if (w.result_fd >= 0) close(w.result_fd);
      if (w.pid > 0) {
        kill(w.pid, SIGKILL);
        while (waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
        }
      }
    }
    if (forward_signals_) {
      for (int i = 0; i < 3; ++i) sigaction(kForwardedSignals[i], &old_forwarded_[i], nullptr);
    }
    g_worker_count = 0;
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }
  std::vector<Worker> workers;

 private:
  bool forward_signals_;
  struct sigaction old_pipe_ {};
  struct sigaction old_forwarded_[3]{};
};

}  // namespace

std::vector<CaseResult> runTasks(const std::vector<CaseSpec>& cases, std::vector<Task> tasks,
                                 const TaskFunction& fn, int jobs, const ProgressFunction& progress,
                                 const CancelFunction& cancelled) {
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const Task& a, const Task& b) { return a.cost > b.cost; });
  int total = 0;
  for (const auto& t : tasks) total += static_cast<int>(t.case_ids.size());
  std::vector<CaseResult> results;
  int done = 0;
  auto collect = [&](std::vector<CaseResult> r) {
    done += static_cast<int>(r.size());
    for (auto& x : r) results.push_back(std::move(x));
    if (progress) progress(done, total);
  };
  const auto stopRequested = [&cancelled]() { return cancelled && cancelled(); };
  if (jobs <= 0) {
    for (const auto& t : tasks) {
      if (stopRequested()) throw RunCancelled();
      collect(runOne(cases, t, fn));
    }
  } else {
    WorkerPool pool(/*forward_signals=*/!cancelled);
    std::vector<Worker>& workers = pool.workers;
    const pid_t parent = getpid();
    auto publishPids = [&workers]() {
      // Block the forwarded signals while the table changes.
      sigset_t block, previous;
      sigemptyset(&block);
      for (int sig : kForwardedSignals) sigaddset(&block, sig);
      sigprocmask(SIG_BLOCK, &block, &previous);
      int n = 0;
      for (const auto& w : workers) {
        if (w.pid > 0 && n < kMaxWorkers) g_worker_pids[n++] = w.pid;
      }
      g_worker_count = n;
      sigprocmask(SIG_SETMASK, &previous, nullptr);
    };
    auto spawn = [&]() {
      int to_worker[2], from_worker[2];
      if (pipe(to_worker) != 0 || pipe(from_worker) != 0) {
        throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
      }
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if (pid == 0) {
        // Die with the parent, even if it is killed with SIGKILL; if it died already between
        // fork() and prctl(), exit now.
        for (int sig : kForwardedSignals) signal(sig, SIG_DFL);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(4);
        for (const auto& w : workers) {
          if (w.task_fd >= 0) close(w.task_fd);
          if (w.result_fd >= 0) close(w.result_fd);
        }
        close(to_worker[1]);
        close(from_worker[0]);
        signal(SIGPIPE, SIG_DFL);
        workerMain(to_worker[0], from_worker[1], cases, tasks, fn);
      }
      close(to_worker[0]);
      close(from_worker[1]);
      Worker w;
      w.pid = pid;
      w.task_fd = to_worker[1];
      w.result_fd = from_worker[0];
      return w;
    };
    std::size_t next = 0;
    const int n_workers = std::min<int>(jobs, static_cast<int>(tasks.size()));
    for (int i = 0; i < n_workers; ++i) {
      workers.push_back(spawn());
      publishPids();
    }
    auto dispatch = [&](Worker& w) {
      while (next < tasks.size()) {
        const int index = static_cast<int>(next++);
        if (writeAll(w.task_fd, std::to_string(index) + "\n")) {
          w.task = index;
          return;
        }
        // The worker is gone; its death is noticed on the result pipe. Requeue the task.
        --next;
        return;
      }
      // Nothing left: close the task pipe so the worker exits.
      close(w.task_fd);
      w.task_fd = -1;
    };
    for (auto& w : workers) dispatch(w);
    auto alive = [&]() {
      for (const auto& w : workers) {
        if (w.result_fd >= 0) return true;
      }
      return false;
    };
    while (alive()) {
      if (stopRequested()) throw RunCancelled();  // ~WorkerPool kills and reaps the workers
      std::vector<pollfd> fds;
      std::vector<std::size_t> index;
      for (std::size_t i = 0; i < workers.size(); ++i) {
        if (workers[i].result_fd >= 0) {
          fds.push_back({workers[i].result_fd, POLLIN, 0});
          index.push_back(i);
        }
      }
      if (poll(fds.data(), fds.size(), cancelled ? kCancelPollMs : -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      }
      for (std::size_t f = 0; f < fds.size(); ++f) {
        if (!(fds[f].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Worker& w = workers[index[f]];
        char chunk[65536];
        const ssize_t n = read(w.result_fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n > 0) {
          w.buffer.append(chunk, static_cast<std::size_t>(n));
          std::size_t nl;
          while ((nl = w.buffer.find('\n')) != std::string::npos) {
            const json line = json::parse(w.buffer.substr(0, nl));
            w.buffer.erase(0, nl + 1);
            std::vector<CaseResult> r;
            for (const auto& x : line.at("results")) r.push_back(caseResultFromJson(x));
            collect(std::move(r));
            w.task = -1;
            dispatch(w);
          }
          continue;
        }
        // EOF: the worker exited (normally after its task pipe closed, or it died).
        close(w.result_fd);
        w.result_fd = -1;
        if (w.task_fd >= 0) close(w.task_fd);
        w.task_fd = -1;
        int status = 0;
        waitpid(w.pid, &status, 0);
        w.pid = -1;
        publishPids();
        if (w.task >= 0) {
          std::string why = WIFSIGNALED(status)
                                ? "signal " + std::to_string(WTERMSIG(status)) + " (" +
                                      strsignal(WTERMSIG(status)) + ")"
                                : "exit status " + std::to_string(WEXITSTATUS(status));
          collect(failedResults(cases, tasks[w.task].case_ids, "worker process died: " + why));
          w.task = -1;
        }
        if (next < tasks.size()) {
          // A Ctrl-C reaches the workers too: no new worker for a run being stopped.
          if (stopRequested()) throw RunCancelled();
          Worker fresh = spawn();
          w = fresh;
          publishPids();
          dispatch(w);
        }
      }
    }
  }
  std::sort(results.begin(), results.end(),
            [](const CaseResult& a, const CaseResult& b) { return a.id < b.id; });
  return results;
}

}  // namespace motomu::harness
