// Integration of one ray segment under the emission-absorption model of the
// rendering contract. Front to back: C += T * C_seg, T *= transmittance.
#pragma once

#include "integrate/special.h"
#include "zsweep/zsweep.h"

namespace zsweep {

// linearSegmentWeights past the series (max(a, b) > special::kSeriesMax, NaN, huge).
void thickSegmentWeights(double a, double b, double* wf, double* wb, double* zeta);

// The message refusing a transfer function of n points (limits::maxTransferFunctionPoints).
std::string tooManyTFPoints(double n);

// The state carried along one ray.
struct RayAccum {
  double r = 0, g = 0, b = 0;  // accumulated colour C
  double T = 1;                // transmittance so far (alpha = 1 - T)
};

// A validated transfer function in a form fast to evaluate. tau already
// includes the scale factor.
class TFTable {
 public:
  // Validates (sorted, finite, rgb in [0,1], tau >= 0, at least one point).
  static Status build(const TransferFunction& tf, TFTable* out);
  size_t size() const { return s_.size(); }
  // Colour and tau at s (the later point holds at a step).
  void eval(double s, double rgbt[4]) const;
  double minS() const { return s_.front(); }
  double maxS() const { return s_.back(); }
  // Largest tau over the scalar interval [lo, hi] (0 means invisible).
  double maxTau(double lo, double hi) const;

  std::vector<double> s_, r_, g_, b_, tau_;
  std::vector<double> inv_ds_;  // 1 / (s_[i] - s_[i-1]); 0 at i = 0 and at steps
};

// Exact: the contract's integral from scalar s0 at the front to s1 at the
// back over path length len >= 0, split at transfer-function breakpoints.
// Within 1e-4 absolute per channel at any optical depth and any length.
void integrateExact(const TFTable& tf, double s0, double s1, double len, RayAccum& acc);

// The seed paper's closed form (its O_n and C_n) with o = tau, c = c * tau at
// the segment ends; no breakpoint splitting. An approximation kept for comparison.
void integratePaper(const TFTable& tf, double s0, double s1, double len, RayAccum& acc);

// Table-based: the same breakpoint splitting as integrateExact, the colour
// weights of each piece from a precomputed table (tableSegmentWeights). Error
// bound: see tableSegmentWeights.
void integrateTable(const TFTable& tf, double s0, double s1, double len, RayAccum& acc);

// Colour weights of one linear piece: tau_f D = a, tau_b D = b (a, b >= 0).
// C_seg = C_f * wf + C_b * wb, transmittance zeta = exp(-(a + b) / 2).
// Relative error of wf, wb and zeta: <= 4e-16 for max(a, b) <= 1/8 and 5e-16 up to 1
// (polynomial tiers, special_tables.h), ~4e-15 beyond (erfcx / Dawson closed forms;
// zeta: exp of the rounded (a + b) / 2). a or b NaN or > 1e200: opaque at the front
// (wf = 1, wb = 0, zeta = 0).
// Inline: the thin pieces, nearly all of a render, cost no call in the renderer.
__attribute__((always_inline)) inline void linearSegmentWeights(double a, double b, double* wf, double* wb,
                                                                double* zeta) {
  if (special::seriesWeights(a, b, wf, wb, zeta)) return;
  thickSegmentWeights(a, b, wf, wb, zeta);
}

// The same weights from a table, bilinear in (log-like m, log-odds of a / (a + b)),
// m = (a + b) / 2, with a short series for thin pieces; zeta = exp(-m) exactly.
// |wf - exact| and |wb - exact| <= kTableWeightError * (1 - zeta) (measured
// bound, tested), so a piece's colour is off by at most 2 kTableWeightError.
extern const double kTableWeightError;
void tableSegmentWeights(double a, double b, double* wf, double* wb, double* zeta);

}  // namespace zsweep
