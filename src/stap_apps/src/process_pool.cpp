#include "process_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace stap::apps {

bool WorkerContext::next_item(std::uint32_t& item) const {
  // Reads of 4 bytes from a pipe are atomic, so every index goes to exactly one worker.
  return read(queue_, &item, sizeof(item)) == static_cast<ssize_t>(sizeof(item));
}

void WorkerContext::report(WorkerReport r) const {
  r.worker = static_cast<std::uint32_t>(worker_);
  if (write(report_, &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r))) {
    // The parent is gone: nobody is left to tell.
  }
}

int run_process_pool(int workers, std::uint32_t items, const ProcessPoolCallbacks& callbacks) {
  const int count = static_cast<int>(std::min<std::uint32_t>(static_cast<std::uint32_t>(std::max(workers, 1)), items));
  int queue[2];
  int reports[2];
  if (pipe(queue) != 0 || pipe(reports) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);  // a child must not flush the parent's buffered output a second time
  std::vector<pid_t> children;
  for (int w = 0; w < count; ++w) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      close(queue[1]);
      close(reports[0]);
      int status = 1;
      try {
        status = callbacks.work(WorkerContext(w, queue[0], reports[1]));
      } catch (const std::exception& e) {
        std::cerr << "worker " << w << ": " << e.what() << "\n";
      }
      std::fflush(nullptr);
      _exit(status);
    }
    children.push_back(pid);
  }
  close(queue[0]);
  close(reports[1]);
  fcntl(reports[0], F_SETFL, fcntl(reports[0], F_GETFL) | O_NONBLOCK);
  std::signal(SIGPIPE, SIG_IGN);  // workers that all died must not kill the feeder: it sees EPIPE and stops
  // A thread feeds the queue, since a full pipe blocks until the workers read.
  std::thread feeder([&] {
    for (std::uint32_t i = 0; i < items; ++i) {
      if (write(queue[1], &i, sizeof(i)) != static_cast<ssize_t>(sizeof(i))) break;
    }
    close(queue[1]);
  });

  const auto drain = [&] {
    WorkerReport r;
    while (read(reports[0], &r, sizeof(r)) == static_cast<ssize_t>(sizeof(r))) {
      if (callbacks.on_report) callbacks.on_report(r);
    }
  };
  int failures = 0;
  while (!children.empty()) {
    pollfd fd{reports[0], POLLIN, 0};
    poll(&fd, 1, static_cast<int>(callbacks.tick_seconds * 1000));
    drain();
    for (auto it = children.begin(); it != children.end();) {
      int status = 0;
      if (waitpid(*it, &status, WNOHANG) == *it) {
        failures += (WIFEXITED(status) && WEXITSTATUS(status) == 0) ? 0 : 1;
        it = children.erase(it);
      } else {
        ++it;
      }
    }
    if (callbacks.on_tick && !children.empty()) callbacks.on_tick(false);
  }
  drain();
  close(reports[0]);
  feeder.join();
  if (callbacks.on_tick) callbacks.on_tick(true);
  return failures;
}

}  // namespace stap::apps
