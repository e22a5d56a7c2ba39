// Counting replacement of the global operator new/delete for the allocation-free tests.
// Include it from exactly ONE translation unit of a test executable (each test_*.cpp is its own
// executable): the replacement functions are defined here, non-inline, as the standard requires.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace fxsmc::test {
/// Number of operator new calls so far in this process.
inline std::atomic<long> g_allocs{0};
}  // namespace fxsmc::test

void* operator new(std::size_t n) {
  ++fxsmc::test::g_allocs;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

/// The counter's own test (each executable has its own replacement): one allocation is seen.
#define FXSMC_ALLOC_COUNTER_SELF_TEST(Suite)                                                 \
  TEST(Suite, CounterSeesAllocations) {                                                      \
    const long before = ::fxsmc::test::g_allocs.load();                                      \
    std::vector<double> v(static_cast<std::size_t>(::fxsmc::test::g_allocs.load() % 7 + 3)); \
    v[0] = 1.0;                                                                              \
    EXPECT_EQ(v[0], 1.0);                                                                    \
    EXPECT_EQ(::fxsmc::test::g_allocs.load() - before, 1);                                   \
  }
