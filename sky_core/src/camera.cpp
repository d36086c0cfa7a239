#include "sky_core/camera.h"

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "sky_core/model.h"
#include "sky_core/sky_params.h"

namespace sky {

ViewBasis cameraBasis(const Camera& camera, int width, int height) {
  const glm::dvec3 forward = directionFromAzimuthElevation(camera.yawDeg, camera.pitchDeg);
  const glm::dvec3 worldUp(0.0, 1.0, 0.0);
  glm::dvec3 right = glm::cross(forward, worldUp);
  if (glm::length(right) < 1e-9)  // looking straight up or down: keep yaw's right
    right = directionFromAzimuthElevation(camera.yawDeg + 90.0, 0.0);
  right = glm::normalize(right);
  const glm::dvec3 up = glm::cross(right, forward);
  const double tanHalf = std::tan(0.5 * camera.fovYDeg * 3.14159265358979323846 / 180.0);
  const double aspect = double(width) / double(height);
  return {forward, right * (tanHalf * aspect), -up * tanHalf};
}

glm::dvec3 cameraRayDirection(const Camera& camera, double x, double y, int width, int height) {
  const ViewBasis b = cameraBasis(camera, width, height);
  return dbl::faceDirection(b.forward, b.right, b.down, (x + 0.5) / width, (y + 0.5) / height);
}

void parallelRows(int rows, unsigned threads, const std::function<void(int)>& body,
                  const std::function<void(double)>& progress) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, unsigned(std::max(rows, 1)));
  std::atomic<int> next{0}, done{0};
  std::mutex progressMutex;
  auto worker = [&] {
    for (int row; (row = next.fetch_add(1)) < rows;) {
      body(row);
      const int finished = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard<std::mutex> lock(progressMutex);
        progress(double(finished) / rows);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace sky
