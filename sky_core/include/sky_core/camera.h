// A pinhole camera looking at the sky from the dome centre, the images views are rendered
// into, and the row-parallel loop the CPU renderers share.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

namespace sky {

struct Camera {
  double yawDeg = 0.0;     // azimuth of the view axis (0 = -Z, 90 = +X)
  double pitchDeg = 10.0;  // elevation of the view axis
  double fovYDeg = 70.0;   // vertical field of view, (0, 179]
};

// A square or rectangular view by its basis: the direction through texel centre (s, t)
// (t = 0 the top row) is normalize(forward + (2s-1) right + (2t-1) down), as
// faceDirection() in shaders/projection.glsl computes it on both backends.
struct ViewBasis {
  glm::dvec3 forward;
  glm::dvec3 right;
  glm::dvec3 down;
};

// The camera's basis for a width x height image: right and down scaled by the half-extent
// of the view plane (tan(fov/2), times the aspect for right). The image's right is the
// camera's right (+X for yaw 0).
ViewBasis cameraBasis(const Camera& camera, int width, int height);

// Unit direction through the centre of pixel (x, y) of a width x height image whose first
// row is the top.
glm::dvec3 cameraRayDirection(const Camera& camera, double x, double y, int width, int height);

// Interleaved linear RGB floats, first row at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;
};

// Runs body(row) for every row in [0, rows) on `threads` threads (0 = all cores).
void parallelRows(int rows, unsigned threads, const std::function<void(int)>& body,
                  const std::function<void(double)>& progress = {});

}  // namespace sky
