// See thread_counting_allocator.hpp. Test code only.
#include "thread_counting_allocator.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define DFCOV_COUNT_WITH_ASAN_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DFCOV_COUNT_WITH_ASAN_HOOKS 1
#endif
#endif

namespace {
// Constant-initialised thread_local in the executable: reading it needs no allocation and no
// call (local-exec TLS), so it is safe inside malloc itself.
thread_local bool t_armed = false;
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_deallocations{0};

void note_allocation() {
  if (t_armed) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void note_deallocation(const volatile void* p) {
  if (t_armed && p != nullptr) g_deallocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(DFCOV_COUNT_WITH_ASAN_HOOKS)

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void* /*p*/, std::size_t /*size*/) { note_allocation(); }
void on_free(const volatile void* p) { note_deallocation(p); }
bool install_hooks() { return __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0; }
const bool g_hooks_installed = install_hooks();
}  // namespace

namespace dfcov::test::thread_alloc {
const char* mechanism() { return g_hooks_installed ? "AddressSanitizer malloc/free hooks" : "none (hooks refused)"; }
}  // namespace dfcov::test::thread_alloc

#else

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note_allocation();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  note_deallocation(p);
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  note_allocation();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* valloc(std::size_t size) noexcept {
  note_allocation();
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  note_allocation();
  return __libc_pvalloc(size);
}
}  // extern "C"

namespace {
void* new_or_null(std::size_t size) {
  note_allocation();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* aligned_new_or_null(std::size_t size, std::align_val_t alignment) {
  note_allocation();
  return __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
}
void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void release(void* p) {
  note_deallocation(p);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t size) { return or_throw(new_or_null(size)); }
void* operator new[](std::size_t size) { return or_throw(new_or_null(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return new_or_null(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return new_or_null(size); }
void* operator new(std::size_t size, std::align_val_t a) { return or_throw(aligned_new_or_null(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return or_throw(aligned_new_or_null(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_new_or_null(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_new_or_null(size, a);
}
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }

namespace dfcov::test::thread_alloc {
const char* mechanism() { return "replaced malloc family and operator new/delete, thread-local arming"; }
}  // namespace dfcov::test::thread_alloc

#endif

namespace dfcov::test::thread_alloc {
void arm() {
  g_allocations.store(0);
  g_deallocations.store(0);
  t_armed = true;
}
void disarm() { t_armed = false; }
std::size_t allocations() { return g_allocations.load(); }
std::size_t deallocations() { return g_deallocations.load(); }
}  // namespace dfcov::test::thread_alloc
