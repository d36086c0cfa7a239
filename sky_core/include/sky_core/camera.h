// A pinhole camera looking at the sky from the dome centre, and CPU rendering of its view.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/evaluator.h"

namespace sky {

struct Camera {
  double yawDeg = 0.0;     // azimuth of the view axis (0 = -Z, 90 = +X)
  double pitchDeg = 10.0;  // elevation of the view axis
  double fovYDeg = 70.0;   // vertical field of view, (0, 179]
};

// Unit direction through the centre of pixel (x, y) of a width x height image whose first
// row is the top. The image's right is the camera's right (+X for yaw 0).
glm::dvec3 cameraRayDirection(const Camera& camera, double x, double y, int width, int height);

// Interleaved linear RGB floats, first row at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;
};

// Renders the camera view with the CPU evaluator on `threads` threads (0 = all cores).
// progress, if set, is called with the fraction done (from one thread at a time).
RgbImage renderCameraCpu(const SkyEvaluator& sky, const Camera& camera, int width, int height,
                         unsigned threads = 0, const std::function<void(double)>& progress = {});

// Runs body(row) for every row in [0, rows) on `threads` threads (0 = all cores).
void parallelRows(int rows, unsigned threads, const std::function<void(int)>& body,
                  const std::function<void(double)>& progress = {});

}  // namespace sky
