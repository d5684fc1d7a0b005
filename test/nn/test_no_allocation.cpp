// predict() does not allocate once its buffers exist: malloc is interposed in this test program and
// counted around repeated frames (1 and 2 threads). Skipped under AddressSanitizer, which owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "golden.hpp"
#include "trav_costmap/nn/cost_net.hpp"
#include "trav_costmap/nn/fast_scnn.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define TRAV_NO_MALLOC_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAV_NO_MALLOC_HOOK 1
#endif
#endif

namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
}  // namespace

#ifndef TRAV_NO_MALLOC_HOOK
// glibc's own entry points; defining malloc & co. here makes every library of the process use these.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
extern "C" void* aligned_alloc(std::size_t a, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
extern "C" int posix_memalign(void** out, std::size_t a, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;
}
#endif

using namespace trav_costmap::nn;

TEST(CostNetAllocation, PredictDoesNotAllocateAfterWarmUp) {
#ifdef TRAV_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc is owned by the sanitizer";
#else
  // The hook counts: a vector allocated while counting must be seen.
  g_mallocs = 0;
  g_counting = true;
  std::vector<int>* probe = new std::vector<int>(1000);
  g_counting = false;
  delete probe;
  ASSERT_GE(g_mallocs.load(), 1) << "malloc interposition is not active";

  for (const char* model : {"costnet_w8.safetensors", "costnet_w4_nolstm.safetensors"}) {
    for (int threads : {1, 2}) {
      CostNet net = CostNet::fromFile(test::dataPath(model), threads);
      const auto& c = net.config();
      const std::size_t n = 300;  // several chunks of patches and of sequences
      std::vector<float> patches(n * c.patchFloats(), 0.3f);
      std::vector<std::int32_t> seq(n * static_cast<std::size_t>(c.seq_len));
      for (std::size_t i = 0; i < seq.size(); ++i) seq[i] = static_cast<std::int32_t>((i * 7) % n);
      std::vector<float> out(n);
      const PatchBatch batch{patches.data(), n, c.in_channels, c.patch_size, c.patch_size};
      const SequenceBatch sq{seq.data(), n, c.seq_len};
      net.predict(batch, {0.5, 0.2}, sq, out.data());  // warm-up: grows the buffers
      g_mallocs = 0;
      g_counting = true;
      for (int r = 0; r < 3; ++r) net.predict(batch, {0.5 + 0.1 * r, 0.2}, sq, out.data());
      g_counting = false;
      EXPECT_EQ(g_mallocs.load(), 0) << model << ", " << threads << " threads";
    }
  }
#endif
}

TEST(FastScnnAllocation, LabelsDoNotAllocateAfterTheFirstImageOfASize) {
#ifdef TRAV_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc is owned by the sanitizer";
#else
  for (int threads : {1, 2}) {
    FastScnn net = FastScnn::fromFile(test::dataPath("fastscnn_small.safetensors"), threads);
    for (const auto& [w, h] : {std::pair<int, int>{96, 64}, {70, 45}}) {
      std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3 * w * h)), labels(static_cast<std::size_t>(w * h));
      for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 13 % 251);
      // The first calls plan the buffers. Which worker runs which range changes from call to call,
      // so per-thread state allocated on first use (the bilinear argmax once had a thread_local row)
      // shows up only sometimes: it failed under ctest -j2 on a loaded machine before that was fixed.
      for (int warm = 0; warm < 2; ++warm) net.labels(rgb.data(), w, h, 3 * static_cast<std::size_t>(w), labels.data());
      g_mallocs = 0;
      g_counting = true;
      for (int r = 0; r < 3; ++r) net.labels(rgb.data(), w, h, 3 * static_cast<std::size_t>(w), labels.data());
      g_counting = false;
      EXPECT_EQ(g_mallocs.load(), 0) << w << "x" << h << ", " << threads << " threads";
    }
  }
#endif
}
