// std::vector whose resize() default-initialises new elements (for double: leaves them as they
// are) instead of value-initialising (zeroing) them, and whose storage is aligned like Eigen's own
// (Eigen::aligned_allocator). The estimator's per-sample columns are written in full right after
// they are sized; zeroing them first cost 10 % of a solve (BM_EstimatorSolve/100000, perf). The
// alignment makes Eigen expressions over Map-ed columns deterministic: Eigen peels scalar
// iterations up to the first aligned element, so on malloc's 16-byte alignment a sum's order and
// exp()'s packet-or-scalar path would depend on where the column landed (measured: 1 and 2 threads
// differed in the last bits).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace vfe {

template <typename T, typename Base = Eigen::aligned_allocator<T>>
class DefaultInitAllocator : public Base {
  using Traits = std::allocator_traits<Base>;

 public:
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U, typename Traits::template rebind_alloc<U>>;
  };
  using Base::Base;

  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    Traits::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
  }
};

template <typename T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace vfe
