// update(), output(), the plant's step and the reference's sample allocate nothing: the global
// operator new is replaced to count (libehs.so's calls resolve to it too), so this test lives
// in its own executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "ehs/c/ehs.h"

namespace {
std::atomic<long> g_allocations{0};
}

// GCC pairs the inlined malloc in operator new with free in operator delete and warns of a
// mismatch; the pairing is correct, since both replacements are ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

TEST(CApiAllocation, TheLoopAllocatesNothing) {
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer libehs.so's operator new binds to the sanitizer's, not to the
  // counting one above, so nothing would be counted: the release build carries this test.
  GTEST_SKIP() << "allocation counting across libehs.so needs the release build";
#endif
  // Every controller of the registry.
  for (const char* type :
       {"robust_nn_backstepping", "robust_backstepping", "pid", "backstepping", "aux_backstepping", "adrc",
        "cf_backstepping", "arc"}) {
    const std::string text = std::string("[controller]\ntype = \"") + type + "\"\n";
    ehs_controller* c = ehs_controller_create(text.c_str(), nullptr);
    ehs_plant* p = ehs_plant_create("", nullptr);
    ehs_trajectory* r = ehs_trajectory_create("", nullptr);
    ASSERT_NE(c, nullptr) << type;
    ASSERT_NE(p, nullptr);
    ASSERT_NE(r, nullptr);
    const long before = g_allocations.load();
    for (int k = 0; k < 2000; ++k) {
      ehs_measurement m{};
      ehs_reference_sample ref{};
      ehs_signals s{};
      double u = 0;
      ehs_plant_measure(p, &m);
      ehs_trajectory_sample(r, k * 1e-4, &ref);
      ehs_controller_output(c, &m, &ref, &u, &s);
      ehs_controller_update(c, &m, &ref, 1e-4, &u, &s);
      ehs_plant_step(p, u, 1e-4);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << type;
    // And the counter counts: a create allocates.
    ehs_controller* again = ehs_controller_create("", nullptr);
    EXPECT_GT(g_allocations.load() - before, 0);
    ehs_controller_free(again);
    ehs_trajectory_free(r);
    ehs_plant_free(p);
    ehs_controller_free(c);
  }
}

}  // namespace
