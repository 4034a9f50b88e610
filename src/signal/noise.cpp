#include "signal/noise.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>

// SSE2 on every x86-64 compiler; AVX2 and AVX-512 with GCC only. They are one kernel template
// inlined into per-target entry points, and Clang rejects the AVX-512 vector arguments of that
// template's default-target instantiation, so Clang builds (the fuzz targets, clang-tidy) keep
// the SSE2 variant, which gives the same results.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define IMPROV_NOISE_X86 1
#include <immintrin.h>
#else
#define IMPROV_NOISE_X86 0
#endif
#if IMPROV_NOISE_X86 && !defined(__clang__)
#define IMPROV_NOISE_WIDE 1
#else
#define IMPROV_NOISE_WIDE 0
#endif

// Java rounds a * b + c twice. A fused multiply-add, which GCC forms by default wherever the
// target has one (the AVX-512 variant, or a -march=native build), would change the last bits:
// the double path would no longer match the reference, nor the float variants one another.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
// GCC warns that the generic kernel templates below pass AVX vectors without AVX enabled. They
// are always inlined into a function of the right target (IMPROV_NOISE_INLINE), so no such call
// is ever compiled.
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

// The generic parts of the float kernel pass vectors by value. A vector passed by value between a
// default-target function and an AVX one goes in different registers on each side, so these must
// never be called, only inlined into a target function, also at -O0: hence always_inline.
#define IMPROV_NOISE_INLINE inline __attribute__((always_inline))

namespace improv::signal {
namespace {

// Ken Perlin's permutation of 0…255, from ImprovedNoise.java (2002).
alignas(64) constexpr std::array<std::uint8_t, 256> kPermutation = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103,
    30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,
    197, 62,  94,  252, 219, 203, 117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174,
    20,  125, 136, 171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231,
    83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143,
    54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169, 200, 196,
    135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124,
    123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,
    182, 189, 28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101,
    155, 167, 43,  172, 9,   129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185,
    112, 104, 218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,
    51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157, 184, 84,  204, 176,
    115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114, 67,  29,  24,  72,  243,
    141, 128, 195, 78,  66,  215, 61,  156, 180};

// The reference's p[]: the permutation twice, so that p[i + 1] needs no mask (i + 1 ≤ 511).
alignas(64) constexpr std::array<std::int32_t, 512> kDoubled = [] {
  std::array<std::int32_t, 512> doubled{};
  for (std::size_t i = 0; i < 256; ++i) doubled[i] = doubled[i + 256] = kPermutation[i];
  return doubled;
}();

// p[i] and p[i + 1] in one entry (low and high 16 bits), so the vector variants fetch both of
// the hashes the reference reads at i and i + 1 with one lookup: 7 lookups a point, not 14.
alignas(64) constexpr std::array<std::int32_t, 512> kPairs = [] {
  std::array<std::int32_t, 512> pairs{};
  for (std::size_t i = 0; i < 512; ++i) pairs[i] = kDoubled[i] | kDoubled[(i + 1) % 512] << 16;
  return pairs;
}();

// ---------------------------------------------------------------------------------------------
// The double reference: ImprovedNoise.java line for line, but for a branchless grad().
// ---------------------------------------------------------------------------------------------

// For a double, or a vector of doubles (GCC vector arithmetic; the float path uses it too).
template <class Double>
IMPROV_NOISE_INLINE Double fade(const Double& t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

double lerp(double t, double a, double b) { return a + t * (b - a); }

// The reference's
//   int h = hash & 15; double u = h<8 ? x : y, v = h<4 ? y : h==12||h==14 ? x : z;
//   return ((h&1)==0 ? u : -u) + ((h&2)==0 ? v : -v);
// with its choices read from tables: the hashes are random, so branches on them mispredict about
// half the time (a scalar noise 5 times slower). Multiplying by ±1 is exact: the sum is the same.
constexpr std::uint8_t kU[16] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1};  // 0 x, 1 y, 2 z
constexpr std::uint8_t kV[16] = {1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 0, 2, 0, 2};

template <class Real>
IMPROV_NOISE_INLINE Real grad(int hash, Real x, Real y, Real z) {
  constexpr Real kSign[2] = {1, -1};
  const int h = hash & 15;
  const Real coordinate[3] = {x, y, z};
  return coordinate[kU[h]] * kSign[h & 1] + coordinate[kV[h]] * kSign[(h >> 1) & 1];
}

// Java's `(int)Math.floor(x) & 255`. Beyond 2^62 (and for NaN or infinity) a double is a
// multiple of 256 (or no number), so the cell is 0; the int64 cast is then never out of range.
int lattice_cell(double floored) {
  return std::fabs(floored) < 0x1p62 ? static_cast<int>(static_cast<std::int64_t>(floored) & 255)
                                     : 0;
}

// ---------------------------------------------------------------------------------------------
// The float path: one transcription of the reference, written over "lanes" (a scalar float, or
// 4, 8 or 16 floats), so that every variant performs the same IEEE operations in the same order.
// ---------------------------------------------------------------------------------------------

// One float, the scalar model every vector variant must reproduce bit for bit.
struct ScalarLanes {
  using F = float;
  using I = std::int32_t;

  F splat(float c) const { return c; }
  I splat_int(std::int32_t c) const { return c; }
  F add(F a, F b) const { return a + b; }
  F sub(F a, F b) const { return a - b; }
  F mul(F a, F b) const { return a * b; }
  I add(I a, I b) const { return a + b; }

  // Sets cell to floor(c) mod 256 and returns c - floor(c) (exact in float). A float beyond
  // 2^31 is a multiple of 256, so its cell is 0, as the vector conversions make it.
  F split(F c, I& cell) const {
    const F floored = std::floor(c);
    cell = std::fabs(floored) < 0x1p31f ? static_cast<I>(floored) & 255 : 0;
    return c - floored;
  }

  // Every variant computes the fade curve in double and rounds it once. A float fade is off by up
  // to 3 ulp, which the lerps multiply by gradient differences of up to 4: 1.7e-6 in all. This
  // way the float path stays within 3e-7 of the double reference.
  F fade(F t) const { return static_cast<float>(signal::fade(static_cast<double>(t))); }

  // first = p[index], second = p[index + 1], for index in [0, 510].
  void permute_pair(I index, I& first, I& second) const {
    first = kDoubled[static_cast<std::size_t>(index)];
    second = kDoubled[static_cast<std::size_t>(index) + 1];
  }

  F grad(I hash, F x, F y, F z) const { return signal::grad(hash, x, y, z); }
};

// The generic kernel takes vectors by reference: GCC notes an ABI change for 64-byte vectors
// passed by value, even to functions that are always inlined.
//
// a + t * (b - a).
template <class Lanes>
IMPROV_NOISE_INLINE typename Lanes::F lerp_lanes(const Lanes& l, const typename Lanes::F& t,
                                                 const typename Lanes::F& a,
                                                 const typename Lanes::F& b) {
  return l.add(a, l.mul(t, l.sub(b, a)));
}

template <class Lanes>
IMPROV_NOISE_INLINE typename Lanes::F noise_lanes(const Lanes& l, const typename Lanes::F& cx,
                                                  const typename Lanes::F& cy,
                                                  const typename Lanes::F& cz) {
  typename Lanes::I X, Y, Z;
  const auto x = l.split(cx, X), y = l.split(cy, Y), z = l.split(cz, Z);
  const auto u = l.fade(x), v = l.fade(y), w = l.fade(z);
  // The reference's A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, ...
  typename Lanes::I pX, pX1, pA, pA1, pB, pB1;
  l.permute_pair(X, pX, pX1);
  const auto A = l.add(pX, Y), B = l.add(pX1, Y);
  l.permute_pair(A, pA, pA1);
  l.permute_pair(B, pB, pB1);
  const auto AA = l.add(pA, Z), AB = l.add(pA1, Z), BA = l.add(pB, Z), BB = l.add(pB1, Z);
  // The corners' hashes: hAA = p[AA], hAA1 = p[AA + 1], ...
  typename Lanes::I hAA, hAA1, hAB, hAB1, hBA, hBA1, hBB, hBB1;
  l.permute_pair(AA, hAA, hAA1);
  l.permute_pair(AB, hAB, hAB1);
  l.permute_pair(BA, hBA, hBA1);
  l.permute_pair(BB, hBB, hBB1);
  const auto x1 = l.sub(x, l.splat(1)), y1 = l.sub(y, l.splat(1)), z1 = l.sub(z, l.splat(1));
  return lerp_lanes(
      l, w,
      lerp_lanes(l, v, lerp_lanes(l, u, l.grad(hAA, x, y, z), l.grad(hBA, x1, y, z)),
                 lerp_lanes(l, u, l.grad(hAB, x, y1, z), l.grad(hBB, x1, y1, z))),
      lerp_lanes(l, v, lerp_lanes(l, u, l.grad(hAA1, x, y, z1), l.grad(hBA1, x1, y, z1)),
                 lerp_lanes(l, u, l.grad(hAB1, x, y1, z1), l.grad(hBB1, x1, y1, z1))));
}

void batch_scalar(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  const ScalarLanes lanes;
  for (std::size_t i = 0; i < n; ++i) out[i] = noise_lanes(lanes, x[i], y[i], z[i]);
}

#if IMPROV_NOISE_X86

// Whole vectors, then the tail through a zero-padded copy, so a short batch runs the same code.
// Inputs are read before the output is written, which makes evaluation in place safe.
template <class Lanes>
IMPROV_NOISE_INLINE void run_batch(const Lanes& l, const float* x, const float* y, const float* z,
                                   float* out, std::size_t n) {
  constexpr std::size_t kWidth = Lanes::kWidth;
  std::size_t i = 0;
  for (; i + kWidth <= n; i += kWidth) {
    l.store(out + i, noise_lanes(l, l.load(x + i), l.load(y + i), l.load(z + i)));
  }
  if (i < n) {
    const std::size_t rest = n - i;
    float px[kWidth] = {}, py[kWidth] = {}, pz[kWidth] = {}, po[kWidth];
    std::memcpy(px, x + i, rest * sizeof(float));
    std::memcpy(py, y + i, rest * sizeof(float));
    std::memcpy(pz, z + i, rest * sizeof(float));
    l.store(po, noise_lanes(l, l.load(px), l.load(py), l.load(pz)));
    std::memcpy(out + i, po, rest * sizeof(float));
  }
}

// SSE2, the x86-64 baseline: no floor instruction and no gather.
struct Sse2Lanes {
  using F = __m128;
  using I = __m128i;
  static constexpr std::size_t kWidth = 4;

  F load(const float* p) const { return _mm_loadu_ps(p); }
  void store(float* p, F a) const { _mm_storeu_ps(p, a); }
  F splat(float c) const { return _mm_set1_ps(c); }
  I splat_int(std::int32_t c) const { return _mm_set1_epi32(c); }
  F add(F a, F b) const { return _mm_add_ps(a, b); }
  F sub(F a, F b) const { return _mm_sub_ps(a, b); }
  F mul(F a, F b) const { return _mm_mul_ps(a, b); }
  I add(I a, I b) const { return _mm_add_epi32(a, b); }

  F split(F c, I& cell) const {
    // Truncate, then step down where truncation rounded a negative value up.
    I truncated = _mm_cvttps_epi32(c);
    F floored = _mm_cvtepi32_ps(truncated);
    const F rounded_up = _mm_cmpgt_ps(floored, c);
    truncated = _mm_add_epi32(truncated, _mm_castps_si128(rounded_up));
    floored = _mm_sub_ps(floored, _mm_and_ps(rounded_up, _mm_set1_ps(1.0f)));
    // |c| ≥ 2^31, infinity and NaN: c is its own floor and the cell is 0 (see ScalarLanes).
    const F in_range = _mm_cmplt_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), c), _mm_set1_ps(0x1p31f));
    floored = _mm_or_ps(_mm_and_ps(in_range, floored), _mm_andnot_ps(in_range, c));
    cell = _mm_and_si128(_mm_and_si128(_mm_castps_si128(in_range), truncated), _mm_set1_epi32(255));
    // + 0 turns the -0 of c = -0 (whose floor here is +0) into the +0 that std::floor gives.
    return _mm_add_ps(_mm_sub_ps(c, floored), _mm_setzero_ps());
  }

  F fade(F t) const {
    const __m128d low = signal::fade(_mm_cvtps_pd(t));
    const __m128d high = signal::fade(_mm_cvtps_pd(_mm_movehl_ps(t, t)));
    return _mm_movelh_ps(_mm_cvtpd_ps(low), _mm_cvtpd_ps(high));
  }

  void permute_pair(I index, I& first, I& second) const {
    alignas(16) std::int32_t i[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(i), index);
    const I pairs = _mm_setr_epi32(kPairs[i[0]], kPairs[i[1]], kPairs[i[2]], kPairs[i[3]]);
    first = _mm_and_si128(pairs, _mm_set1_epi32(0xffff));
    second = _mm_srli_epi32(pairs, 16);
  }

  F grad(I hash, F x, F y, F z) const {
    const I h = _mm_and_si128(hash, _mm_set1_epi32(15));
    const F below8 =
        _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(h, _mm_set1_epi32(8)), _mm_setzero_si128()));
    const F u = _mm_or_ps(_mm_and_ps(below8, x), _mm_andnot_ps(below8, y));
    const F below4 = _mm_castsi128_ps(_mm_cmplt_epi32(h, _mm_set1_epi32(4)));
    const F twelve_or_fourteen =
        _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_or_si128(h, _mm_set1_epi32(2)), _mm_set1_epi32(14)));
    const F x_or_z =
        _mm_or_ps(_mm_and_ps(twelve_or_fourteen, x), _mm_andnot_ps(twelve_or_fourteen, z));
    const F v = _mm_or_ps(_mm_and_ps(below4, y), _mm_andnot_ps(below4, x_or_z));
    // Bit 0 of h negates u, bit 1 negates v: move each to the sign bit.
    const F u_sign = _mm_castsi128_ps(_mm_slli_epi32(h, 31));
    const F v_sign = _mm_castsi128_ps(_mm_slli_epi32(_mm_and_si128(h, _mm_set1_epi32(2)), 30));
    return _mm_add_ps(_mm_xor_ps(u, u_sign), _mm_xor_ps(v, v_sign));
  }
};

#if IMPROV_NOISE_WIDE

#define IMPROV_AVX2 __attribute__((target("avx2")))

// AVX2: floor instruction, lookups by gather from the pair table.
struct Avx2Lanes {
  using F = __m256;
  using I = __m256i;
  static constexpr std::size_t kWidth = 8;

  IMPROV_AVX2 F load(const float* p) const { return _mm256_loadu_ps(p); }
  IMPROV_AVX2 void store(float* p, F a) const { _mm256_storeu_ps(p, a); }
  IMPROV_AVX2 F splat(float c) const { return _mm256_set1_ps(c); }
  IMPROV_AVX2 I splat_int(std::int32_t c) const { return _mm256_set1_epi32(c); }
  IMPROV_AVX2 F add(F a, F b) const { return _mm256_add_ps(a, b); }
  IMPROV_AVX2 F sub(F a, F b) const { return _mm256_sub_ps(a, b); }
  IMPROV_AVX2 F mul(F a, F b) const { return _mm256_mul_ps(a, b); }
  IMPROV_AVX2 I add(I a, I b) const { return _mm256_add_epi32(a, b); }

  IMPROV_AVX2 F split(F c, I& cell) const {
    const F floored = _mm256_floor_ps(c);
    // Beyond int32 the conversion gives 0x80000000, whose low byte is the right cell, 0.
    cell = _mm256_and_si256(_mm256_cvttps_epi32(floored), _mm256_set1_epi32(255));
    return _mm256_sub_ps(c, floored);
  }

  IMPROV_AVX2 F fade(F t) const {
    const __m256d low = signal::fade(_mm256_cvtps_pd(_mm256_castps256_ps128(t)));
    const __m256d high = signal::fade(_mm256_cvtps_pd(_mm256_extractf128_ps(t, 1)));
    return _mm256_set_m128(_mm256_cvtpd_ps(high), _mm256_cvtpd_ps(low));
  }

  IMPROV_AVX2 void permute_pair(I index, I& first, I& second) const {
    const I pairs = _mm256_i32gather_epi32(kPairs.data(), index, 4);
    first = _mm256_and_si256(pairs, _mm256_set1_epi32(0xffff));
    second = _mm256_srli_epi32(pairs, 16);
  }

  IMPROV_AVX2 F grad(I hash, F x, F y, F z) const {
    const I h = _mm256_and_si256(hash, _mm256_set1_epi32(15));
    // blendv picks its second operand where the mask's sign bit is set: bit 3 of h is h >= 8.
    const F u = _mm256_blendv_ps(x, y, _mm256_castsi256_ps(_mm256_slli_epi32(h, 28)));
    const F below4 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(4), h));
    const F twelve_or_fourteen = _mm256_castsi256_ps(
        _mm256_cmpeq_epi32(_mm256_or_si256(h, _mm256_set1_epi32(2)), _mm256_set1_epi32(14)));
    const F v = _mm256_blendv_ps(_mm256_blendv_ps(z, x, twelve_or_fourteen), y, below4);
    const F u_sign = _mm256_castsi256_ps(_mm256_slli_epi32(h, 31));
    const F v_sign =
        _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_and_si256(h, _mm256_set1_epi32(2)), 30));
    return _mm256_add_ps(_mm256_xor_ps(u, u_sign), _mm256_xor_ps(v, v_sign));
  }
};

#define IMPROV_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi")))

// AVX-512 with VBMI: the 256-byte permutation lives in four registers and one lookup of 16
// indices is two byte permutes and a blend, instead of a gather through memory. Every index
// lookup below is p[i] = permutation[i mod 256], so only the low byte of each lane matters.
struct Avx512VbmiLanes {
  using F = __m512;
  using I = __m512i;
  static constexpr std::size_t kWidth = 16;
  // The zero-masking forms with every lane selected are the plain instructions; GCC 12's plain
  // intrinsics start from an "undefined" register that -Wmaybe-uninitialized reports.
  static constexpr __mmask16 kAll = 0xffff;
  static constexpr __mmask8 kHalf = 0xff;

  IMPROV_AVX512 Avx512VbmiLanes()
      : table0(_mm512_load_si512(kPermutation.data())),
        table1(_mm512_load_si512(kPermutation.data() + 64)),
        table2(_mm512_load_si512(kPermutation.data() + 128)),
        table3(_mm512_load_si512(kPermutation.data() + 192)) {}

  IMPROV_AVX512 F load(const float* p) const { return _mm512_loadu_ps(p); }
  IMPROV_AVX512 void store(float* p, F a) const { _mm512_storeu_ps(p, a); }
  IMPROV_AVX512 F splat(float c) const { return _mm512_set1_ps(c); }
  IMPROV_AVX512 I splat_int(std::int32_t c) const { return _mm512_set1_epi32(c); }
  IMPROV_AVX512 F add(F a, F b) const { return _mm512_add_ps(a, b); }
  IMPROV_AVX512 F sub(F a, F b) const { return _mm512_sub_ps(a, b); }
  IMPROV_AVX512 F mul(F a, F b) const { return _mm512_mul_ps(a, b); }
  IMPROV_AVX512 I add(I a, I b) const { return _mm512_add_epi32(a, b); }

  IMPROV_AVX512 F split(F c, I& cell) const {
    const F floored =
        _mm512_maskz_roundscale_ps(kAll, c, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    cell = _mm512_and_si512(_mm512_maskz_cvttps_epi32(kAll, floored), _mm512_set1_epi32(255));
    return _mm512_sub_ps(c, floored);
  }

  IMPROV_AVX512 F fade(F t) const {
    const __m512d low = signal::fade(_mm512_maskz_cvtps_pd(kHalf, _mm512_extractf32x8_ps(t, 0)));
    const __m512d high = signal::fade(_mm512_maskz_cvtps_pd(kHalf, _mm512_extractf32x8_ps(t, 1)));
    return _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_maskz_cvtpd_ps(kHalf, low)),
                              _mm512_maskz_cvtpd_ps(kHalf, high), 1);
  }

  IMPROV_AVX512 void permute_pair(I index, I& first, I& second) const {
    first = permute(index);
    second = permute(_mm512_add_epi32(index, _mm512_set1_epi32(1)));
  }

  IMPROV_AVX512 I permute(I index) const {
    // Bits 0-6 of each byte index 128 bytes (two registers); bit 7 picks the upper half.
    const I low = _mm512_permutex2var_epi8(table0, index, table1);
    const I high = _mm512_permutex2var_epi8(table2, index, table3);
    const I looked_up = _mm512_mask_blend_epi8(_mm512_movepi8_mask(index), low, high);
    return _mm512_and_si512(looked_up, _mm512_set1_epi32(255));
  }

  IMPROV_AVX512 F grad(I hash, F x, F y, F z) const {
    const I h = _mm512_and_si512(hash, _mm512_set1_epi32(15));
    const F u = _mm512_mask_blend_ps(_mm512_test_epi32_mask(h, _mm512_set1_epi32(8)), x, y);
    const __mmask16 below4 = _mm512_cmplt_epi32_mask(h, _mm512_set1_epi32(4));
    const __mmask16 twelve_or_fourteen =
        _mm512_cmpeq_epi32_mask(_mm512_or_si512(h, _mm512_set1_epi32(2)), _mm512_set1_epi32(14));
    const F v = _mm512_mask_blend_ps(below4, _mm512_mask_blend_ps(twelve_or_fourteen, z, x), y);
    const I u_sign = _mm512_maskz_slli_epi32(kAll, h, 31);
    const I v_sign = _mm512_maskz_slli_epi32(kAll, _mm512_and_si512(h, _mm512_set1_epi32(2)), 30);
    return _mm512_add_ps(_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(u), u_sign)),
                         _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(v), v_sign)));
  }

  I table0, table1, table2, table3;
};

#endif  // IMPROV_NOISE_WIDE

// One entry point per instruction set; flatten also inlines the lane helpers into it.
__attribute__((flatten)) void batch_sse2(const float* x, const float* y, const float* z, float* out,
                                         std::size_t n) {
  run_batch(Sse2Lanes{}, x, y, z, out, n);
}

#if IMPROV_NOISE_WIDE

IMPROV_AVX2 __attribute__((flatten)) void batch_avx2(const float* x, const float* y, const float* z,
                                                     float* out, std::size_t n) {
  run_batch(Avx2Lanes{}, x, y, z, out, n);
}

IMPROV_AVX512 __attribute__((flatten)) void batch_avx512_vbmi(const float* x, const float* y,
                                                              const float* z, float* out,
                                                              std::size_t n) {
  run_batch(Avx512VbmiLanes{}, x, y, z, out, n);
}

#endif  // IMPROV_NOISE_WIDE
#endif  // IMPROV_NOISE_X86

NoiseIsa detect_best_isa() {
#if IMPROV_NOISE_WIDE
  // __builtin_cpu_supports also checks that the operating system saves the vector registers.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512vbmi")) {
    return NoiseIsa::kAvx512Vbmi;
  }
  if (__builtin_cpu_supports("avx2")) return NoiseIsa::kAvx2;
  return NoiseIsa::kSse2;
#elif IMPROV_NOISE_X86
  return NoiseIsa::kSse2;
#else
  return NoiseIsa::kScalar;
#endif
}

// ---------------------------------------------------------------------------------------------
// Interpolants (see the header for the formula and why).
// ---------------------------------------------------------------------------------------------

constexpr double kN0LatticeRate = 2.0;                // lattice units per second along x, N0
constexpr double kSlopeY = 0.3819660112501051;        // 2 - golden ratio
constexpr double kSlopeZ = 0.2320508075688772;        // sqrt(3) - 1.5
constexpr double kOctaveShiftY = 158.2167011199731;   // 256 (golden ratio - 1)
constexpr double kOctaveShiftZ = 106.03867196751236;  // 256 (sqrt(2) - 1)
constexpr double kGain = 0.75;

struct LatticePoint {
  double x, y, z;
};

// The part of an interpolant's lattice point that does not depend on the seed.
LatticePoint interpolant_path(int octave, double t_seconds) {
  const double s = kN0LatticeRate * static_cast<double>(1 << octave) * t_seconds;  // exact
  return {s, octave * kOctaveShiftY + kSlopeY * s, octave * kOctaveShiftZ + kSlopeZ * s};
}

int clamp_octave(int octave) { return std::clamp(octave, 0, kOctaveCount - 1); }

// noise -> [0, 1]. A NaN (from a non-finite time or seed) gives the centre, 0.5.
double to_unit(double n) { return std::isnan(n) ? 0.5 : std::clamp(0.5 + kGain * n, 0.0, 1.0); }
float to_unit(float n) {
  return std::isnan(n) ? 0.5f : std::clamp(0.5f + static_cast<float>(kGain) * n, 0.0f, 1.0f);
}

// c modulo the noise period 256, exactly (every step is exact in double).
// Truncation through int64 instead of std::floor, which is a library call on the x86-64
// baseline: exact for |c| < 2^60, which every finite time times a frequency here is; anything
// else (too large, infinite, NaN) takes the floor.
double reduce_to_period(double c) {
  const double q = c * (1.0 / 256.0);
  if (!(std::abs(q) < 0x1p52)) return c - 256.0 * std::floor(q);
  double whole = static_cast<double>(static_cast<std::int64_t>(q));
  if (whole > q) whole -= 1;  // truncation went up for a negative c
  return c - 256.0 * whole;
}

// seed_offset + path_part (already reduced) modulo 256, as a float. The sum of a seed in
// [0, 256) and a reduced part needs at most one subtraction; other seeds take the general way.
float wrap_to_period(double seed_offset, double reduced_path) {
  double c = seed_offset + reduced_path;
  if (c >= 256.0 && c < 512.0) {
    c -= 256.0;
  } else if (!(c >= 0.0 && c < 256.0)) {
    c = reduce_to_period(c);
  }
  return static_cast<float>(c);
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15u;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

// The top 24 bits of a hash as a lattice offset in [0, 256), in steps of 1/65536.
double lattice_offset(std::uint64_t hash) { return static_cast<double>(hash >> 40) * 0x1p-16; }

}  // namespace

double noise(double x, double y, double z) {
  const auto& p = kDoubled;
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int X = lattice_cell(fx), Y = lattice_cell(fy), Z = lattice_cell(fz);
  x -= fx;
  y -= fy;
  z -= fz;
  const double u = fade(x), v = fade(y), w = fade(z);
  const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z,  //
      B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
  return lerp(
      w,
      lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
           lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
      lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
           lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
}

float noisef(float x, float y, float z) { return noise_lanes(ScalarLanes{}, x, y, z); }

NoiseIsa noise_best_isa() {
  static const NoiseIsa best = detect_best_isa();
  return best;
}

bool noise_isa_supported(NoiseIsa isa) {
  return static_cast<int>(isa) <= static_cast<int>(noise_best_isa());
}

void noise_batch(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                 std::span<float> out) {
  noise_batch(noise_best_isa(), x, y, z, out);
}

void noise_batch(NoiseIsa isa, std::span<const float> x, std::span<const float> y,
                 std::span<const float> z, std::span<float> out) {
  const std::size_t n = out.size();
  assert(x.size() >= n && y.size() >= n && z.size() >= n);
  if (n == 0) return;
  if (!noise_isa_supported(isa)) isa = noise_best_isa();
  switch (isa) {
#if IMPROV_NOISE_WIDE
    case NoiseIsa::kAvx512Vbmi:
      return batch_avx512_vbmi(x.data(), y.data(), z.data(), out.data(), n);
    case NoiseIsa::kAvx2:
      return batch_avx2(x.data(), y.data(), z.data(), out.data(), n);
#endif
#if IMPROV_NOISE_X86
    case NoiseIsa::kSse2:
      return batch_sse2(x.data(), y.data(), z.data(), out.data(), n);
#endif
    default:
      return batch_scalar(x.data(), y.data(), z.data(), out.data(), n);
  }
}

NoiseSeed seed_for(std::uint64_t actor_key, std::uint64_t instance_key) {
  const std::uint64_t h = splitmix64(splitmix64(actor_key) ^ instance_key);
  return {lattice_offset(splitmix64(h + 1)), lattice_offset(splitmix64(h + 2)),
          lattice_offset(splitmix64(h + 3))};
}

float interpolant(int octave, double t_seconds, NoiseSeed seed) {
  const LatticePoint p = interpolant_path(clamp_octave(octave), t_seconds);
  return static_cast<float>(to_unit(noise(seed.x + p.x, seed.y + p.y, seed.z + p.z)));
}

void interpolant_octaves(double t_seconds, NoiseSeed seed, std::span<float, kOctaveCount> out) {
  for (int octave = 0; octave < kOctaveCount; ++octave) {
    out[static_cast<std::size_t>(octave)] = interpolant(octave, t_seconds, seed);
  }
}

void interpolant_gather(std::size_t count, const std::uint8_t* octaves, const double* times,
                        const NoiseSeed* seeds, float* x, float* y, float* z, float* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const LatticePoint path = interpolant_path(clamp_octave(octaves[i]), times[i]);
    x[i] = wrap_to_period(seeds[i].x, reduce_to_period(path.x));
    y[i] = wrap_to_period(seeds[i].y, reduce_to_period(path.y));
    z[i] = wrap_to_period(seeds[i].z, reduce_to_period(path.z));
  }
  noise_batch(std::span<const float>(x, count), std::span<const float>(y, count),
              std::span<const float>(z, count), std::span<float>(out, count));
  for (std::size_t i = 0; i < count; ++i) out[i] = to_unit(out[i]);
}

void interpolant_batch(int octave, double t_seconds, std::span<const NoiseSeed> seeds,
                       std::span<float> out) {
  const std::size_t n = std::min(seeds.size(), out.size());
  // Floats cannot hold a lattice coordinate like 2^10 * t exactly, so the path is reduced
  // modulo the period in double first: the floats are then below 256, resolved to 2^-16.
  const LatticePoint path = interpolant_path(clamp_octave(octave), t_seconds);
  const LatticePoint reduced = {reduce_to_period(path.x), reduce_to_period(path.y),
                                reduce_to_period(path.z)};
  constexpr std::size_t kChunk = 64;
  float x[kChunk], y[kChunk], z[kChunk];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t count = std::min(kChunk, n - begin);
    for (std::size_t i = 0; i < count; ++i) {
      const NoiseSeed& seed = seeds[begin + i];
      x[i] = wrap_to_period(seed.x, reduced.x);
      y[i] = wrap_to_period(seed.y, reduced.y);
      z[i] = wrap_to_period(seed.z, reduced.z);
    }
    const std::span<float> chunk = out.subspan(begin, count);
    noise_batch(std::span<const float>(x, count), std::span<const float>(y, count),
                std::span<const float>(z, count), chunk);
    for (float& value : chunk) value = to_unit(value);
  }
}

}  // namespace improv::signal
