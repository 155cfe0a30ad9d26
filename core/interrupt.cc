#include "core/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

namespace crashlab::core {
namespace {

std::recursive_mutex& Mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

std::set<std::string>& Paths() {
  static std::set<std::string> paths;
  return paths;
}

sigset_t InterruptSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

void WaitForInterrupt() {
  const sigset_t set = InterruptSignals();
  int signal = 0;
  if (sigwait(&set, &signal) != 0) return;
  Mutex().lock();  // never unlocked: the process ends here
  for (const std::string& path : Paths()) {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::fprintf(stderr, "\ncrashlab: interrupted (signal %d); its temporary files are removed\n",
               signal);
  std::fflush(stderr);
  ::_exit(128 + signal);
}

}  // namespace

void InstallInterruptCleanup() {
  const sigset_t set = InterruptSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(WaitForInterrupt).detach();
}

void RegisterTemporaryPath(const std::string& path) {
  std::lock_guard<std::recursive_mutex> lock(Mutex());
  Paths().insert(path);
}

void ReleaseTemporaryPath(const std::string& path) {
  std::lock_guard<std::recursive_mutex> lock(Mutex());
  Paths().erase(path);
}

namespace internal {
void LockInterrupts() { Mutex().lock(); }
void UnlockInterrupts() { Mutex().unlock(); }
}  // namespace internal

}  // namespace crashlab::core
