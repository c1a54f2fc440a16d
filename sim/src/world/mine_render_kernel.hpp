#pragma once
// The float kernel of MineWorld::render_run: N pixels of one run at a time (GCC/Clang vector extensions;
// SSE2 or NEON at N = 4, AVX2 at N = 8), the same operations lane by lane whatever N, and no fused
// multiply-adds (-ffp-contract=off), so a pixel's result does not depend on the width. Coordinates are
// relative to the camera (the noise lattice's too: an integer cell and a float fraction per run), so float
// keeps about a micrometre over the render range. Every decision (which plane, support or not, the end
// of the run, in range or not) also reports whether float could have got it wrong: a lane within a margin
// of a boundary is marked, and the caller redoes it in double (render_pixel), so the decisions are the
// double path's. The depth and albedo of the other lanes differ from it by float rounding alone.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#if defined(__SSE2__)
#include <immintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace strata::sim::world::render_kernel {

// A lattice coordinate along one surface axis: (cell + fraction) at the camera's nominal hit origin plus
// per_m metres along the axis (the per-lane offset).
struct LatticeAxis {
  std::int32_t cell = 0;
  float fraction = 0.0f, per_m = 0.0f;
};
struct Lookup {
  LatticeAxis a, b;
};

// One run's constants (render_row builds them from RowSetup; names as there). Lengths in metres from
// the camera, the cell's frame.
struct RunConstants {
  double d0[3] = {}, dc[3] = {};  // double: Kernel::run computes rays in double and then rounds them
  float dc_f[3] = {};
  float gx = 0.0f, gy = 0.0f, gz = 0.0f, g_inner_y = 0.0f, g_inner_z = 0.0f;
  float o_y = 0.0f, inner_hw = 0.0f;
  bool supports = false, x_pos = false, z_pos = false;
  // Supports: the camera's x from support k0 (an index near it), the last index, spacing, half-thickness.
  float rel0 = 0.0f, k0 = 0.0f, last_support = 0.0f, spacing = 0.0f, inv_spacing = 0.0f, half_thickness = 0.0f;
  float inv_max_range_sq = 0.0f, amplitude = 0.0f;
  // albedo = clamp(base + scale[0] tex(texture[0]) + scale[1] tex(texture[1])); scale[1] = 0: one layer.
  Lookup relief, texture[2], support_texture;
  float albedo_base = 0.0f, albedo_scale[2] = {};
  float support_base = 0.0f, support_shade_weight = 0.0f, support_weight = 0.0f;
  // The albedo is computed for depths in (albedo_from_m, albedo_to_m] (supports: support_albedo_from_m);
  // elsewhere the lane gets 1 (DepthImageView's dark limit).
  float albedo_from_m = 0.0f, support_albedo_from_m = 0.0f, albedo_to_m = 0.0f;
  const float* relief_corners = nullptr;   // PaddedValueNoise2d::corners()
  const float* texture_corners = nullptr;
  const float* support_shades = nullptr;  // per support index
  bool with_albedo = false;
};

// Which lanes end the run and which need the double path (bit k: lane k).
struct BlockMasks {
  unsigned ends = 0, exact = 0;
};

// The lane types (GCC takes vector_size from a constant, not from a template parameter).
template <int N>
struct Lanes;
template <>
struct Lanes<4> {
  using F = float __attribute__((vector_size(16)));
  using I = std::int32_t __attribute__((vector_size(16)));
};
template <>
struct Lanes<8> {
  using F = float __attribute__((vector_size(32)));
  using I = std::int32_t __attribute__((vector_size(32)));
};

template <int N>
struct Kernel {
  using F = typename Lanes<N>::F;
  using I = typename Lanes<N>::I;

  template <typename V, typename T, std::size_t... k>
  [[gnu::always_inline]] static V broadcast(T x, std::index_sequence<k...>) {
    return V{(static_cast<void>(k), x)...};
  }
  template <std::size_t... k>
  [[gnu::always_inline]] static I lane_index(std::index_sequence<k...>) {
    return I{static_cast<std::int32_t>(k)...};
  }
  [[gnu::always_inline]] static F splat(float x) { return broadcast<F>(x, std::make_index_sequence<N>{}); }
  [[gnu::always_inline]] static I splat_i(std::int32_t x) { return broadcast<I>(x, std::make_index_sequence<N>{}); }
  [[gnu::always_inline]] static F select(I mask, F a, F b) {
    return std::bit_cast<F>((mask & std::bit_cast<I>(a)) | (~mask & std::bit_cast<I>(b)));
  }
  [[gnu::always_inline]] static I select_i(I mask, I a, I b) { return (mask & a) | (~mask & b); }
  [[gnu::always_inline]] static F abs(F x) { return std::bit_cast<F>(std::bit_cast<I>(x) & splat_i(0x7FFFFFFF)); }
  // a < b ? a : b and a > b ? a : b, lane by lane (x86's minps and maxps are exactly these).
  [[gnu::always_inline]] static F min(F a, F b) {
#if defined(__AVX__)
    if constexpr (N == 8) return std::bit_cast<F>(_mm256_min_ps(std::bit_cast<__m256>(a), std::bit_cast<__m256>(b)));
#endif
#if defined(__SSE2__)
    if constexpr (N == 4) return std::bit_cast<F>(_mm_min_ps(std::bit_cast<__m128>(a), std::bit_cast<__m128>(b)));
#endif
    return select(a < b, a, b);
  }
  [[gnu::always_inline]] static F max(F a, F b) {
#if defined(__AVX__)
    if constexpr (N == 8) return std::bit_cast<F>(_mm256_max_ps(std::bit_cast<__m256>(a), std::bit_cast<__m256>(b)));
#endif
#if defined(__SSE2__)
    if constexpr (N == 4) return std::bit_cast<F>(_mm_max_ps(std::bit_cast<__m128>(a), std::bit_cast<__m128>(b)));
#endif
    return select(a > b, a, b);
  }
  // Floor, exact for |x| < 2^31: run() keeps every lane's distances finite and far below that.
  [[gnu::always_inline]] static F floor(F x) {
    const F t = __builtin_convertvector(__builtin_convertvector(x, I), F);
    return select(t > x, t - splat(1.0f), t);
  }
  // Correctly rounded, lane by lane (the compiler makes it one instruction where the target has it).
  [[gnu::always_inline]] static F sqrt(F x) {
#if defined(__AVX__)
    if constexpr (N == 8) return std::bit_cast<F>(_mm256_sqrt_ps(std::bit_cast<__m256>(x)));
#endif
#if defined(__SSE2__)
    if constexpr (N == 4) return std::bit_cast<F>(_mm_sqrt_ps(std::bit_cast<__m128>(x)));
#elif defined(__aarch64__)
    if constexpr (N == 4) return std::bit_cast<F>(vsqrtq_f32(std::bit_cast<float32x4_t>(x)));
#endif
    F r;
    for (int k = 0; k < N; ++k) r[k] = std::sqrt(x[k]);
    return r;
  }
  [[gnu::always_inline]] static unsigned bits(I mask) {
#if defined(__AVX__)
    if constexpr (N == 8) return static_cast<unsigned>(_mm256_movemask_ps(std::bit_cast<__m256>(mask)));
#endif
#if defined(__SSE2__)
    if constexpr (N == 4) return static_cast<unsigned>(_mm_movemask_ps(std::bit_cast<__m128>(mask)));
#endif
    unsigned m = 0;
    for (int k = 0; k < N; ++k) m |= (mask[k] != 0 ? 1u : 0u) << k;
    return m;
  }

  template <std::size_t... k>
  [[gnu::always_inline]] static F gather(const float* table, I index, std::index_sequence<k...>) {
    return F{table[index[k]]...};
  }
  // The four corners of each lane's cell: one 16-byte load per lane, transposed.
  [[gnu::always_inline]] static void corners_of(const float* corners, I index, F& v00, F& v10, F& v01, F& v11) {
#if defined(__SSE2__)
    const auto transpose = [&](int k0, __m128& c0, __m128& c1, __m128& c2, __m128& c3) {
      const __m128 q0 = _mm_loadu_ps(corners + index[k0]), q1 = _mm_loadu_ps(corners + index[k0 + 1]);
      const __m128 q2 = _mm_loadu_ps(corners + index[k0 + 2]), q3 = _mm_loadu_ps(corners + index[k0 + 3]);
      const __m128 l01 = _mm_unpacklo_ps(q0, q1), h01 = _mm_unpackhi_ps(q0, q1);
      const __m128 l23 = _mm_unpacklo_ps(q2, q3), h23 = _mm_unpackhi_ps(q2, q3);
      c0 = _mm_movelh_ps(l01, l23);
      c1 = _mm_movehl_ps(l23, l01);
      c2 = _mm_movelh_ps(h01, h23);
      c3 = _mm_movehl_ps(h23, h01);
    };
    if constexpr (N == 4) {
      __m128 c0, c1, c2, c3;
      transpose(0, c0, c1, c2, c3);
      v00 = std::bit_cast<F>(c0);
      v10 = std::bit_cast<F>(c1);
      v01 = std::bit_cast<F>(c2);
      v11 = std::bit_cast<F>(c3);
      return;
    }
#if defined(__AVX__)
    if constexpr (N == 8) {
      __m128 a0, a1, a2, a3, b0, b1, b2, b3;
      transpose(0, a0, a1, a2, a3);
      transpose(4, b0, b1, b2, b3);
      v00 = std::bit_cast<F>(_mm256_set_m128(b0, a0));
      v10 = std::bit_cast<F>(_mm256_set_m128(b1, a1));
      v01 = std::bit_cast<F>(_mm256_set_m128(b2, a2));
      v11 = std::bit_cast<F>(_mm256_set_m128(b3, a3));
      return;
    }
#endif
#endif
    for (int k = 0; k < N; ++k) {
      float c[4];
      std::memcpy(c, corners + index[k], sizeof c);
      v00[k] = c[0];
      v10[k] = c[1];
      v01[k] = c[2];
      v11[k] = c[3];
    }
  }

  // Bilinear value noise at (a, b) metres from the lookup's origin, as PaddedValueNoise2d::value in float.
  [[gnu::always_inline]] static F noise(const float* corners, const Lookup& l, F a_m, F b_m) {
    const F qa = splat(l.a.fraction) + a_m * splat(l.a.per_m);
    const F qb = splat(l.b.fraction) + b_m * splat(l.b.per_m);
    const F fa_floor = floor(qa), fb_floor = floor(qb);
    const F fa = qa - fa_floor, fb = qb - fb_floor;
    const I ia = (__builtin_convertvector(fa_floor, I) + splat_i(l.a.cell)) & splat_i(255);
    const I ib = (__builtin_convertvector(fb_floor, I) + splat_i(l.b.cell)) & splat_i(255);
    const I index = ((ib << 8) | ia) << 2;
    F v00, v10, v01, v11;
    corners_of(corners, index, v00, v10, v01, v11);
    const F bottom = v00 + (v10 - v00) * fa, top = v01 + (v11 - v01) * fa;
    return bottom + (top - bottom) * fb;
  }
  [[gnu::always_inline]] static F clamp_unit(F v) { return max(min(v, splat(1.0f)), splat(0.0f)); }

  // Lanes col .. col + N - 1 into depth[k] and albedo[k] (albedo only with_albedo).
  template <bool kWall>
  [[gnu::always_inline]] static BlockMasks run(const RunConstants& r, int col, float* depth, float* albedo) {
    // The ray at the last column that is a multiple of 8, in double and rounded once (in float, d0 + c dc
    // would lose the small components' precision), plus the few columns since in float: a pixel's ray
    // does not depend on the block it is drawn in.
    const int base0 = col & ~7, base1 = base0 + 8;
    const I lane_col = splat_i(col) + lane_index(std::make_index_sequence<N>{});
    const I second = lane_col >= splat_i(base1);
    const F offset = __builtin_convertvector(lane_col - select_i(second, splat_i(base1), splat_i(base0)), F);
    const auto ray = [&](int axis) {
      const auto at = [&](int c) { return splat(static_cast<float>(r.d0[axis] + static_cast<double>(c) * r.dc[axis])); };
      return select(second, at(base1), at(base0)) + offset * splat(r.dc_f[axis]);
    };
    const F dx = ray(0), dy = ray(1), dz = ray(2);
    const F ax = abs(dx), ay = abs(dy), az = abs(dz);
    const F a_w = kWall ? ay : az;
    const F g_w = splat(kWall ? r.gy : r.gz);
    const F zero = splat(0.0f);
    const I steep = a_w > splat(1.0e-6f);  // else the double path decides (and the lane stays finite)
    const F inv_a = select(steep, splat(1.0f) / a_w, zero);
    const F t_exit = g_w * inv_a;
    // Position errors of float grow with the distance; the margin is some hundred times them.
    const F margin = splat(2.0e-5f) + splat(4.0e-6f) * t_exit;
    const auto near = [&](F e) { return abs(e) < margin; };
    // Metres by which the ray misses the other plane (> 0: the wall comes first) and overshoots the end.
    const F other = (splat(r.gz) * ay - splat(r.gy) * az) * inv_a;
    const F overshoot = t_exit * ax - splat(r.gx);
    I ends = (kWall ? other < zero : other >= zero) | (overshoot > zero);
    I exact = near(other) | near(overshoot) | ~steep;
    const F d_sq = dx * dx + dy * dy + dz * dz;
    const F range_scale = d_sq * splat(r.inv_max_range_sq);
    // In range, and (near) whether float could have decided it wrongly.
    const auto in_range = [&](F t, I& near_limit) {
      const F e = t * t * range_scale - splat(1.0f);
      near_limit = abs(e) < splat(2.0e-5f);
      return e <= zero;
    };

    I on_support = splat_i(0);
    F t_support = zero, support_index = zero;
    if (r.supports) {
      // The stretch outside the supports' opening (support_hit's) starts where the ray leaves the
      // opening by its side (|y| = inner_hw) or, upwards, its top; the floor may come first.
      const auto reciprocal = [&](F a) { return select(a > splat(1.0e-6f), splat(1.0f) / a, splat(1.0e12f)); };
      const F inv_other = reciprocal(kWall ? az : ay);
      const F t_side = splat(r.g_inner_y) * (kWall ? inv_a : inv_other);
      F t_inner = min(t_side, t_exit);
      if (r.z_pos) t_inner = min(t_inner, splat(r.g_inner_z) * (kWall ? inv_other : inv_a));
      I stretch = t_inner < t_exit;
      if constexpr (!kWall) {
        if (!r.z_pos) exact |= near((t_exit - t_side) * ay);  // the floor meets the opening's side
      }
      I exact_support = splat_i(0);
      support_test(r, t_inner, t_exit, dx, near, exact_support, on_support, t_support, support_index);
      on_support &= stretch;
      exact |= exact_support & stretch;
    }

    // The plane's hit with relief (support lanes are replaced below).
    const F a_m = t_exit * dx, b_m = t_exit * (kWall ? dz : dy);
    const F relief_m = splat(r.amplitude) * noise(r.relief_corners, r.relief, a_m, b_m);
    const I grazing = a_w * a_w < splat(0.04f) * d_sq;
    const F per_incidence = select(grazing, splat(1.0f) / (splat(0.2f) * sqrt(d_sq)), inv_a);
    const F t = t_exit + relief_m * per_incidence;
    I near_exit, near_relief;
    const I found = in_range(t_exit, near_exit) & in_range(t, near_relief);
    exact |= ~on_support & (near_exit | near_relief);
    F value = select(found, t, zero);
    F shade_value = zero;
    if (r.with_albedo) {
      const I needed = ~on_support & (t > splat(r.albedo_from_m)) & (t <= splat(r.albedo_to_m));
      F albedo_value = splat(1.0f);
      if (bits(needed) != 0) {
        F tex = splat(r.albedo_base) + splat(r.albedo_scale[0]) * noise(r.texture_corners, r.texture[0], a_m, b_m);
        if (r.albedo_scale[1] != 0.0f) {
          tex = tex + splat(r.albedo_scale[1]) * noise(r.texture_corners, r.texture[1], a_m, b_m);
        }
        albedo_value = select(needed, clamp_unit(tex), albedo_value);
      }
      shade_value = select(found, albedo_value, zero);
    }
    if (bits(on_support) != 0) {
      I near_support;
      const I support_found = in_range(t_support, near_support);
      exact |= on_support & near_support;
      value = select(on_support, select(support_found, t_support, zero), value);
      if (r.with_albedo) shade_value = select(on_support, select(support_found, splat(1.0f), zero), shade_value);
      const I needed = on_support & (t_support > splat(r.support_albedo_from_m)) & (t_support <= splat(r.albedo_to_m));
      if (r.with_albedo && bits(needed) != 0) {
        const I index = __builtin_convertvector(max(min(support_index, splat(r.last_support)), zero), I);
        const F shade = gather(r.support_shades, index, std::make_index_sequence<N>{});
        const F sa = t_support * dx, sb = t_support * (dy + dz);
        const F tex = splat(r.support_base) + splat(r.support_shade_weight) * shade +
                      splat(r.support_weight) * noise(r.texture_corners, r.support_texture, sa, sb);
        shade_value = select(needed & support_found, clamp_unit(tex), shade_value);
      }
    }
    std::memcpy(depth, &value, sizeof value);
    if (r.with_albedo) std::memcpy(albedo, &shade_value, sizeof shade_value);
    return {bits(ends), bits(exact)};
  }

  // support_hit's test on the stretch [t_inner, t_exit] (render_run's, in float with margins).
  template <typename Near>
  [[gnu::always_inline]] static void support_test(const RunConstants& r, F t_inner, F t_exit, F dx, const Near& near,
                                                  I& exact,
                           I& on_support, F& t_support, F& support_index) {
    const F zero = splat(0.0f), one = splat(1.0f), h = splat(r.half_thickness), s = splat(r.spacing),
            inv_s = splat(r.inv_spacing), k0 = splat(r.k0), last = splat(r.last_support);
    const F rel = splat(r.rel0) + t_inner * dx;  // from support k0
    const F x_exit = splat(r.rel0) + t_exit * dx;
    const F nearest = max(min(floor(rel * inv_s + splat(0.5f)) + k0, last), zero);
    const F off = abs(rel - (nearest - k0) * s) - h;
    const I at_inner = off <= zero;
    exact |= near(off);
    F next, face;
    if (r.x_pos) {
      next = max(zero, floor((rel + h) * inv_s) + one + k0);
      face = (next - k0) * s - h;
    } else {
      next = min(last, zero - floor((h - rel) * inv_s) - one + k0);
      face = (next - k0) * s + h;
    }
    const F beyond = r.x_pos ? x_exit - face : face - x_exit;  // >= 0: the face is on the stretch
    const I next_valid = (next >= zero) & (next <= last);
    const I at_face = ~at_inner & next_valid & (beyond >= zero);
    // A face met with dx = 0 is a degenerate case for the double path (and t_support stays finite).
    exact |= ~at_inner & next_valid & (near(beyond) | (dx == zero));
    on_support = at_inner | at_face;
    t_support = select(at_inner, t_inner, select(at_face & (dx != zero), (face - splat(r.rel0)) / dx, zero));
    support_index = select(at_inner, nearest, next);
  }
};

}  // namespace strata::sim::world::render_kernel
