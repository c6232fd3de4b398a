#pragma once
// Internal: the short vectors the scanning loops compute with, and the attribute that
// compiles such a loop twice on x86-64.
//
// GCC's vector extensions lower these types to whatever the target has (SSE2 pairs in the
// portable x86-64 build, scalar code elsewhere). CDIST_SIMD_CLONES adds a second version
// for x86-64-v3 processors (AVX2, FMA; chosen by CPU features, not model, once at load
// time), so a portable binary still runs the wide version where the machine has it.

#include <cstdint>

namespace cdist::detail {

typedef double Double2 __attribute__((vector_size(16)));
typedef std::int64_t Mask2d __attribute__((vector_size(16)));
typedef double Double4 __attribute__((vector_size(32)));
typedef std::int64_t Mask4d __attribute__((vector_size(32)));
typedef float Float4 __attribute__((vector_size(16)));
typedef std::int32_t Mask4f __attribute__((vector_size(16)));
typedef std::int32_t Int4 __attribute__((vector_size(16)));
typedef float Float8 __attribute__((vector_size(32)));
typedef std::int32_t Mask8f __attribute__((vector_size(32)));
typedef std::int32_t Int8 __attribute__((vector_size(32)));

/// Views memory as a vector: `lanesAt<Float8>(p)` reads or writes the eight floats at p,
/// which need be aligned only to a float (the types below carry aligned(4) and may_alias).
template <class V> struct Unaligned;
template <> struct Unaligned<Float4> { typedef float type __attribute__((vector_size(16), aligned(4), may_alias)); };
template <> struct Unaligned<Float8> { typedef float type __attribute__((vector_size(32), aligned(4), may_alias)); };
template <> struct Unaligned<Int4> { typedef std::int32_t type __attribute__((vector_size(16), aligned(4), may_alias)); };
template <> struct Unaligned<Int8> { typedef std::int32_t type __attribute__((vector_size(32), aligned(4), may_alias)); };
template <> struct Unaligned<Double2> { typedef double type __attribute__((vector_size(16), aligned(8), may_alias)); };
template <> struct Unaligned<Double4> { typedef double type __attribute__((vector_size(32), aligned(8), may_alias)); };
#define CDIST_LANES_AT(V, pointer) (*reinterpret_cast<::cdist::detail::Unaligned<V>::type*>(pointer))
#define CDIST_CONST_LANES_AT(V, pointer) (*reinterpret_cast<const ::cdist::detail::Unaligned<V>::type*>(pointer))

}  // namespace cdist::detail

// A build that already targets AVX2 (e.g. -march=native) needs no clones; GCC 12 also stops
// with an internal compiler error on these clones under -march=native with AVX-512. Under
// ThreadSanitizer the clones' resolver (an ifunc, run while the program is relocated, before
// the sanitizer's runtime is up) is instrumented and crashes at start-up: no clones there.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__) && !defined(__SANITIZE_THREAD__)
#define CDIST_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
// The same choice made by hand, for loops whose lane width differs between the two versions
// (the point scans). The environment variable CDIST_NO_X86_64_V3 (any value) makes those take
// the portable version on any processor: the tests run them that way too.
#define CDIST_X86_64_V3_DISPATCH 1
#include <cstdlib>
namespace cdist::detail {
inline bool hasX86_64_V3() {
  static const bool yes = __builtin_cpu_supports("x86-64-v3") && !std::getenv("CDIST_NO_X86_64_V3");
  return yes;
}
}  // namespace cdist::detail
#else
#define CDIST_SIMD_CLONES
#define CDIST_X86_64_V3_DISPATCH 0
#endif
