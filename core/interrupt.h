// Interrupts: SIGINT, SIGTERM and SIGHUP remove every staging folder and
// temporary file in flight, then end the process with 128 + the signal.
#pragma once

#include <string>

namespace crashlab::core {

// Call first in main(), before any thread starts: blocks the three signals in
// every thread and waits for them on a thread of its own, so the cleanup runs
// as ordinary code, not in a signal handler.
void InstallInterruptCleanup();

// Paths (files or folders) removed on an interrupt, until released. Thread
// safe; an interrupt waits for a Release in progress to finish.
void RegisterTemporaryPath(const std::string& path);
void ReleaseTemporaryPath(const std::string& path);

// Runs `f` while no interrupt cleanup can run (a commit of outputs).
template <typename F>
void WithoutInterrupts(F&& f);

namespace internal {
void LockInterrupts();
void UnlockInterrupts();
}  // namespace internal

template <typename F>
void WithoutInterrupts(F&& f) {
  internal::LockInterrupts();
  try {
    f();
  } catch (...) {
    internal::UnlockInterrupts();
    throw;
  }
  internal::UnlockInterrupts();
}

}  // namespace crashlab::core
