#pragma once
// State layouts of the filter models (docs/ALGORITHM.md "States", paper eq. 19/20): V (15 states),
// V&ATT (21), its wing models with second-order flexure (24, 30) and the 18-state model of
// V&ATT+wavelet. Each layout has exactly ONE table: the offsets of its 3-vector blocks (−1 = block absent) and
// the state count. Every matrix and vector type of the filter is sized from that table.
//
//   block        frame  unit     meaning
//   dv           n      m/s      SIMU velocity error δV = Ṽ − V
//   phi          n      rad      SIMU attitude error φ, C̃_bn = (I − [φ×]) C_bn
//   accel_bias   b      m/s²     accelerometer bias ε_a (measured = true + ε_a)
//   gyro_bias    b      rad/s    gyro bias ε_g
//   zeta_stat    b      rad      static mounting misalignment, nominal C_ab = (I − [ζ×]) true C_ab
//   zeta_flex    b      rad      flexure part of ζ (first-order Gauss-Markov by default, the paper's
//                                random walk, or second order in 24/30); absent in V and 18 states
//   zeta_flex_rate b    rad/s    ζ̇_flex of the second-order flexure model (24 states only)
//   lever_arm    a      m        lever-arm error δr = true − nominal (static part)
//   lever_flex   a      m        linear flexure r_f of the lever arm (30 states only)
//   lever_flex_rate a   m/s      ṙ_f (30 states only)
//
// The first two blocks (dv, phi) are the only ones coupled to the others by F; the flexure
// block(s) have their own decoupled dynamics (process_model.hpp), the rest are constants. The
// filter's propagation relies on that structure (rows 0..kDyn-1 of F have no ζ columns).

#include <Eigen/Core>
#include <cstdint>

namespace tadds::filter {

/// The variants compared by the paper (same numbering as idl/AlignmentState.idl FilterVariant).
enum class Variant : std::uint32_t {
  kV = 0,           ///< velocity matching, 15 states
  kVAtt = 1,        ///< velocity + attitude matching, 21 states (ζ_stat constant, ζ_flex Gauss-Markov)
  kVAttWavelet = 2  ///< velocity + attitude matching on denoised data, 18 states (one ζ, ζ̇ = 0)
};
// (The 24-state model is V&ATT with a second-order flexure; it is a state model of the kVAtt
// variant, chosen by pipeline::StateModel, not a variant of its own.)

const char* variant_name(Variant v);  ///< "v", "vatt", "vatt-wavelet"
/// Parses "v", "vatt", "vatt-wavelet"; throws tadds::Error naming the text otherwise.
Variant parse_variant(const char* text);

/// Velocity matching: [δV, φ, ε_a, ε_g, δr].
struct LayoutV {
  static constexpr int kDv = 0;
  static constexpr int kPhi = 3;
  static constexpr int kAccelBias = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kZetaStat = -1;
  static constexpr int kZetaFlex = -1;
  static constexpr int kZetaFlexRate = -1;
  static constexpr int kLeverArm = 12;
  static constexpr int kLeverFlex = -1;
  static constexpr int kLeverFlexRate = -1;
  static constexpr int kN = 15;
};

/// Velocity + attitude matching (paper eq. 19): [δV, φ, ε_a, ε_g, ζ_stat, ζ_flex, δr].
struct LayoutVAtt {
  static constexpr int kDv = 0;
  static constexpr int kPhi = 3;
  static constexpr int kAccelBias = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kZetaStat = 12;
  static constexpr int kZetaFlex = 15;
  static constexpr int kZetaFlexRate = -1;
  static constexpr int kLeverArm = 18;
  static constexpr int kLeverFlex = -1;
  static constexpr int kLeverFlexRate = -1;
  static constexpr int kN = 21;
};

/// Velocity + attitude matching with the flexure as a critically damped second-order
/// Gauss-Markov process (the wing model of docs/simulation.md): [δV, φ, ε_a, ε_g, ζ_stat, ζ_flex,
/// ζ̇_flex, δr].
struct LayoutVAtt24 {
  static constexpr int kDv = 0;
  static constexpr int kPhi = 3;
  static constexpr int kAccelBias = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kZetaStat = 12;
  static constexpr int kZetaFlex = 15;
  static constexpr int kZetaFlexRate = 18;
  static constexpr int kLeverArm = 21;
  static constexpr int kLeverFlex = -1;
  static constexpr int kLeverFlexRate = -1;
  static constexpr int kN = 24;
};

/// The wing model: LayoutVAtt24 plus the linear flexure of the lever arm as a second-order
/// Gauss-Markov process, whose rate ṙ_f the velocity match sees (eq. 8) instead of treating it as
/// white measurement noise: [δV, φ, ε_a, ε_g, ζ_stat, ζ_flex, ζ̇_flex, δr, r_f, ṙ_f].
struct LayoutVAtt30 {
  static constexpr int kDv = 0;
  static constexpr int kPhi = 3;
  static constexpr int kAccelBias = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kZetaStat = 12;
  static constexpr int kZetaFlex = 15;
  static constexpr int kZetaFlexRate = 18;
  static constexpr int kLeverArm = 21;
  static constexpr int kLeverFlex = 24;
  static constexpr int kLeverFlexRate = 27;
  static constexpr int kN = 30;
};

/// Velocity + attitude matching with one constant ζ (paper eq. 20): [δV, φ, ε_a, ε_g, ζ, δr].
struct LayoutVAtt18 {
  static constexpr int kDv = 0;
  static constexpr int kPhi = 3;
  static constexpr int kAccelBias = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kZetaStat = 12;
  static constexpr int kZetaFlex = -1;
  static constexpr int kZetaFlexRate = -1;
  static constexpr int kLeverArm = 15;
  static constexpr int kLeverFlex = -1;
  static constexpr int kLeverFlexRate = -1;
  static constexpr int kN = 18;
};

/// Rows/columns 0..kDyn-1 (δV, φ) are the only ones with dynamics.
inline constexpr int kDyn = 6;

template <class L>
inline constexpr bool kHasZeta = L::kZetaStat >= 0;
template <class L>
inline constexpr bool kHasFlex = L::kZetaFlex >= 0;
template <class L>
inline constexpr bool kHasFlexRate = L::kZetaFlexRate >= 0;
template <class L>
inline constexpr bool kHasLeverFlex = L::kLeverFlex >= 0;
/// Size of the flexure block: ζ_flex, or ζ_flex and ζ̇_flex (contiguous, see layout_is_valid).
template <class L>
inline constexpr int kFlexDim = kHasFlexRate<L> ? 6 : 3;

template <class L>
constexpr bool layout_is_valid() {
  // Blocks in the documented order, contiguous, filling exactly kN states.
  int next = 0;
  const int offs[10] = {L::kDv,       L::kPhi,          L::kAccelBias, L::kGyroBias,  L::kZetaStat,
                        L::kZetaFlex, L::kZetaFlexRate, L::kLeverArm,  L::kLeverFlex, L::kLeverFlexRate};
  for (int o : offs) {
    if (o < 0) continue;
    if (o != next) return false;
    next += 3;
  }
  const bool flex_ok = L::kZetaFlexRate < 0 || (L::kZetaFlex >= 0 && L::kZetaFlexRate == L::kZetaFlex + 3);
  const bool lever_ok =
      (L::kLeverFlex < 0) == (L::kLeverFlexRate < 0) && (L::kLeverFlex < 0 || L::kLeverFlexRate == L::kLeverFlex + 3);
  return next == L::kN && L::kDv == 0 && L::kPhi == 3 && flex_ok && lever_ok;
}
static_assert(layout_is_valid<LayoutV>());
static_assert(layout_is_valid<LayoutVAtt>());
static_assert(layout_is_valid<LayoutVAtt18>());
static_assert(layout_is_valid<LayoutVAtt24>());
static_assert(layout_is_valid<LayoutVAtt30>());
static_assert(!kHasFlex<LayoutVAtt18> || kHasZeta<LayoutVAtt18>);

template <class L>
using StateVec = Eigen::Matrix<double, L::kN, 1>;
template <class L>
using StateCov = Eigen::Matrix<double, L::kN, L::kN>;
/// Jacobian of an M-dimensional measurement with respect to the state.
template <class L, int M>
using MeasJac = Eigen::Matrix<double, M, L::kN>;

}  // namespace tadds::filter
