// See heap_interposer.hpp. Test code only: never linked into product code.
#include "heap_interposer.hpp"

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
using dfcov::test::heap::note_allocation;
using dfcov::test::heap::note_deallocation;
}  // namespace

#if defined(DFCOV_COUNT_WITH_ASAN_HOOKS)

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void* /*p*/, std::size_t /*size*/) { note_allocation(); }
void on_free(const volatile void* p) { note_deallocation(p); }
}  // namespace

namespace dfcov::test::heap {
bool install() {
  static const bool installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
  return installed;
}
const char* mechanism() { return "AddressSanitizer malloc/free hooks"; }
}  // namespace dfcov::test::heap

#else  // replace the allocation functions themselves

extern "C" {
// glibc's own entry points: what the public names resolve to without replacement.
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

namespace dfcov::test::heap {
bool install() { return true; }
const char* mechanism() { return "replaced malloc family and operator new/delete"; }
}  // namespace dfcov::test::heap

#endif
