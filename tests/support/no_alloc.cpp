// Replacement global operator new/delete that count calls while an AllocationGuard is alive,
// and the throwing eigen_assert handler of eigen_test_config.hpp.
#include "no_alloc.hpp"

#include <cstdlib>
#include <new>
#include <sstream>

namespace leeway::test {
namespace {
thread_local std::size_t g_news = 0;
thread_local std::size_t g_deletes = 0;

void* allocate(std::size_t size) {
  ++g_news;
  if (size == 0) size = 1;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t size, std::align_val_t align) {
  ++g_news;
  const auto a = static_cast<std::size_t>(align);
  std::size_t rounded = (size + a - 1) / a * a;
  if (rounded == 0) rounded = a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  ++g_deletes;
  std::free(p);
}
}  // namespace

[[noreturn]] void eigen_assertion_failed(const char* expression, const char* file, int line) {
  std::ostringstream os;
  os << "Eigen assertion failed: " << expression << " (" << file << ":" << line << ")";
  throw EigenAssertion(os.str());
}

bool EigenAssertion::is_malloc_check() const {
  return std::string(what()).find("heap allocation is forbidden") != std::string::npos;
}

std::string AllocationReport::describe() const {
  std::ostringstream os;
  os << "allocations in guarded scope: " << news << " new, " << deletes << " delete"
     << (eigen_malloc ? ", and Eigen attempted malloc" : "");
  return os.str();
}

AllocationGuard::AllocationGuard()
    : news_at_start_(g_news),
      deletes_at_start_(g_deletes),
      eigen_was_allowed_(Eigen::internal::is_malloc_allowed()) {
  Eigen::internal::set_is_malloc_allowed(false);
}

AllocationGuard::~AllocationGuard() { Eigen::internal::set_is_malloc_allowed(eigen_was_allowed_); }

AllocationReport AllocationGuard::report() const {
  AllocationReport r;
  r.news = g_news - news_at_start_;
  r.deletes = g_deletes - deletes_at_start_;
  return r;
}

}  // namespace leeway::test

// The replaceable global allocation functions ([new.delete]); all forms funnel into three.
void* operator new(std::size_t size) { return leeway::test::allocate(size); }
void* operator new[](std::size_t size) { return leeway::test::allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return leeway::test::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return leeway::test::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t align) { return leeway::test::allocate_aligned(size, align); }
void* operator new[](std::size_t size, std::align_val_t align) { return leeway::test::allocate_aligned(size, align); }
void operator delete(void* p) noexcept { leeway::test::release(p); }
void operator delete[](void* p) noexcept { leeway::test::release(p); }
void operator delete(void* p, std::size_t) noexcept { leeway::test::release(p); }
void operator delete[](void* p, std::size_t) noexcept { leeway::test::release(p); }
void operator delete(void* p, std::align_val_t) noexcept { leeway::test::release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { leeway::test::release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { leeway::test::release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { leeway::test::release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { leeway::test::release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { leeway::test::release(p); }
