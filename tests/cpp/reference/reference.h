// Brute-force reference renderer for the rendering contract
// (docs/rendering-contract.md). It shares no code with cpp/: it includes the
// public header only for the plain structs MeshInput, TransferFunction, Camera
// and RenderOptions, and calls nothing from the core.
//
// Per pixel it intersects the ray's whole line with every face triangle (binned
// by a conservative screen-space bounding box), sorts the hits, decides
// inside/outside by the parity of boundary hits from t = -inf, and integrates
// the emission-absorption model numerically on every inside stretch with t > 0.
//
// Degenerate rays: the line is tested against each triangle in a per-ray shear
// frame (Woop, Benthin, Wald 2013) where every vertex is transformed once per ray,
// so all triangles see the same coordinates. Edge-function signs are exact (a
// floating-point filter, then an FMA-based exact expansion), and a zero sign is
// resolved by a symbolic perturbation of the ray to (eps, eps^2) in the shear
// frame. The perturbed line is in general position with respect to every edge
// and vertex, so a crossing through a shared edge or vertex is counted exactly
// once, and a line lying in a face crosses it zero times.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace zsref {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;     // linear, clamped to [0,1]; alpha = 1 - transmittance
  std::vector<uint8_t> rgba8;  // floor(255 v + 0.5)
};

// One intersection of the line with a face triangle.
struct Hit {
  double t;       // signed path length along the unit direction
  double s;       // scalar, barycentric on the triangle
  bool boundary;  // triangle used by one cell
  uint32_t tri;   // index into triangles()
};

// An inside stretch of the ray with t > 0, scalar linear in t between s0 and s1.
struct Segment {
  double t0, t1, s0, s1;
};

struct FaceTriangle {
  uint32_t v[3];   // sorted vertex ids
  uint32_t cells;  // number of cells using it
};

// The contract's transfer function, evaluated directly: piecewise linear in s,
// constant beyond the ends, the later point holding at a step; tau * scale.
void evalTransferFunction(const zsweep::TransferFunction& tf, double s, double rgbt[4]);

// The contract's pixel ray: origin and unit direction.
void pixelRay(const zsweep::Camera& cam, int width, int height, int i, int j, double origin[3], double dir[3]);

// Integrates one inside stretch (front to back: scalar s0 at the front, s1 at the
// back, path length len) into colour c and transmittance T. Independent of
// cpp/integrate: split at transfer-function breakpoints, then on each linear piece
// the colour is integrated over optical depth by adaptive Gauss-Legendre.
void integrateSegment(const zsweep::TransferFunction& tf, double s0, double s1, double len, long double c[3],
                      long double* T);

class Reference {
 public:
  // Copies the mesh; false with a message on invalid input.
  bool setMesh(const zsweep::MeshInput& mesh, std::string* error = nullptr);

  // All intersections of the line origin + t dir (every t), sorted by t.
  std::vector<Hit> traceLine(const double origin[3], const double dir[3]) const;
  // The inside stretches with t > 0, front to back.
  std::vector<Segment> insideSegments(const double origin[3], const double dir[3]) const;
  // Colour and alpha along one ray (unclamped, no background).
  void shadeRay(const zsweep::TransferFunction& tf, const double origin[3], const double dir[3], double rgba[4]) const;

  Image render(const zsweep::TransferFunction& tf, const zsweep::Camera& cam, const zsweep::RenderOptions& opt) const;

  const std::vector<FaceTriangle>& triangles() const { return tris_; }
  size_t boundaryTriangles() const { return num_boundary_; }
  size_t droppedTriangles() const { return num_dropped_; }
  size_t overusedTriangles() const { return num_overused_; }  // used by 3+ cells

 private:
  struct RayFrame;
  std::vector<Hit> traceCandidates(const RayFrame& frame, const uint32_t* cand, size_t n) const;
  std::vector<Segment> segmentsFromHits(const std::vector<Hit>& hits) const;

  std::vector<double> pts_;
  std::vector<float> scalars_;
  std::vector<FaceTriangle> tris_;
  size_t num_boundary_ = 0, num_dropped_ = 0, num_overused_ = 0;
};

}  // namespace zsref
