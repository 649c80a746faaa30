#include "files/mapped_read.h"

#include <csetjmp>
#include <csignal>
#include <mutex>

namespace thicket::files {
namespace {

// One guarded read in progress: the bytes it declared and where its fault returns to. Lives in
// guarded_mapped_read's frame, which stays alive while the read runs.
struct Guard {
  const char* begin;
  const char* end;
  Guard* outer;  // the guard this one is nested in, on the same thread
  sigjmp_buf jump;
};

// The innermost guard of this thread. A plain pointer: the handler reads it on the faulting
// thread (a SIGBUS from a memory access is delivered to the thread that made it), after the
// guard has set it, so reading it allocates nothing.
thread_local Guard* t_innermost = nullptr;

struct sigaction g_previous;

// Whatever the process would have done without this handler.
void pass_on(int signal, siginfo_t* info, void* context) {
  if (g_previous.sa_flags & SA_SIGINFO) {
    if (g_previous.sa_sigaction != nullptr) {
      g_previous.sa_sigaction(signal, info, context);
      return;
    }
  } else if (g_previous.sa_handler != SIG_DFL && g_previous.sa_handler != SIG_IGN) {
    g_previous.sa_handler(signal);
    return;
  }
  // The default action (a SIGBUS from a fault cannot be ignored: returning would re-run the
  // access for ever). A fault re-runs its access when the handler returns and dies of it, as
  // without thicket; a SIGBUS sent by kill() is raised again, pending until the handler returns.
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigemptyset(&fallback.sa_mask);
  ::sigaction(SIGBUS, &fallback, nullptr);
  if (info == nullptr || info->si_code <= 0) ::raise(signal);
}

void on_sigbus(int signal, siginfo_t* info, void* context) {
  // si_code > 0: raised by the kernel for an access, so si_addr is the address accessed.
  if (info != nullptr && info->si_code > 0) {
    const char* at = static_cast<const char*>(info->si_addr);
    for (Guard* g = t_innermost; g != nullptr; g = g->outer) {
      if (at >= g->begin && at < g->end) siglongjmp(g->jump, 1);
    }
  }
  pass_on(signal, info, context);
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_sigaction = on_sigbus;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGBUS, &action, &g_previous);
  });
}

}  // namespace

bool guarded_mapped_read(const void* begin, size_t bytes, void (*read)(void*), void* context) {
  install_once();
  Guard guard;
  guard.begin = static_cast<const char*>(begin);
  guard.end = guard.begin + bytes;
  guard.outer = t_innermost;
  // savemask = 1: the jump from the handler restores this signal mask, in which SIGBUS is not
  // blocked (the kernel blocks it while the handler runs), so the next fault is caught too.
  if (sigsetjmp(guard.jump, 1) != 0) {
    t_innermost = guard.outer;  // drops this guard and any nested in it that the jump left
    return false;
  }
  t_innermost = &guard;
  // Popped on an exception as on a normal return.
  struct Pop {
    Guard& g;
    ~Pop() { t_innermost = g.outer; }
  } pop{guard};
  read(context);
  return true;
}

}  // namespace thicket::files
