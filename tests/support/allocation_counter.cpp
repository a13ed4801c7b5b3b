// Interposes glibc's malloc family (the executable's definitions win over libc's), so every heap
// allocation is seen: operator new, Eigen's aligned_malloc, the middleware's C code.
#include "allocation_counter.hpp"

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t align, std::size_t size);
}

namespace adaptarm::testing {
namespace {
std::atomic<std::uint64_t> g_counted{0};
thread_local bool t_counting = false;  // initial-exec TLS of the executable: no allocation to read it
thread_local bool t_tracing = false;
// ADAPTARM_TRACE_ALLOCATIONS=N: print the stack of the first N counted allocations (to find them).
std::atomic<long> g_traces_left{-1};

void trace() {
  if (g_traces_left.load() < 0) {
    const char* n = std::getenv("ADAPTARM_TRACE_ALLOCATIONS");
    g_traces_left = n ? std::atol(n) : 0;
  }
  if (g_traces_left.fetch_sub(1) <= 0) return;
  t_tracing = true;  // backtrace() may allocate itself
  void* frames[24];
  const int n = backtrace(frames, 24);
  (void)!write(2, "--- counted allocation:\n", 24);
  backtrace_symbols_fd(frames, n, 2);
  t_tracing = false;
}
inline void count() {
  if (!t_counting || t_tracing) return;
  g_counted.fetch_add(1, std::memory_order_relaxed);
  trace();
}
}  // namespace

void count_allocations_on_this_thread() { t_counting = true; }
std::uint64_t counted_allocations() { return g_counted.load(std::memory_order_relaxed); }

}  // namespace adaptarm::testing

using adaptarm::testing::count;

extern "C" {
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t align, std::size_t size) {
  count();
  return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  count();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  count();
  void* p = __libc_memalign(align, size);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
