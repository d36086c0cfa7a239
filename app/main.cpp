#include <cstdio>
#include "sky_core/camera.h"
#include "sky_export/image_io.h"
int main(int argc, char** argv) {
  sky::Style style;
  if (argc > 2) style.sun.elevationDeg = atof(argv[2]);
  if (argc > 3) style.render.model = *sky::parseModelTier(argv[3]);
  if (argc > 4) style.ground.mode = sky::GroundMode(atoi(argv[4]));
  sky::SkyEvaluator ev(style);
  sky::Camera cam; cam.fovYDeg = 100; cam.pitchDeg = 20;
  auto img = sky::renderCameraCpu(ev, cam, 480, 270);
  sky::ImageWriteOptions o; o.tonemap = style.tonemap;
  auto err = sky::writeImage(argv[1], img, o);
  if (!err.empty()) { fprintf(stderr, "%s\n", err.c_str()); return 1; }
  auto z = ev.radiance({0,1,0}); auto hz = ev.radiance({0,0.05,-1});
  printf("zenith %g %g %g  horizon %g %g %g\n", z.x,z.y,z.z,hz.x,hz.y,hz.z);
}
