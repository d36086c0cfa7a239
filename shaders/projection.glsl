// Texel -> direction for the images we render, shared by the GPU renderer and the CPU
// backend so both look along exactly the same directions (same GLSL/C++ subset as
// sky_model.glsl). s, t in [0, 1] are texel centres; t = 0 is the image's top row.

#ifndef AOAS_PROJECTION_GLSL
#define AOAS_PROJECTION_GLSL

// A cube face (or any square view) by its basis: the direction through the face centre,
// and the directions that s and t grow along. OpenGL's +X face, for instance, has
// forward = +X, right = -Z, down = -Y (OpenGL's cube-map table: sc = -z, tc = -y).
Real3 faceDirection(IN(Real3) forward, IN(Real3) right, IN(Real3) down, Real s, Real t) {
  return normalize(forward + right * (Real(2) * s - Real(1)) + down * (Real(2) * t - Real(1)));
}

// A 2:1 latitude-longitude panorama. Latitude +90° at the top row; longitude falls from
// +180° at the left edge to -180° at the right, so the centre column looks along
// longitude 0 = +Z (OpenEXR's envmap convention) and u = 0.25 along +X. yaw (radians) turns
// the whole panorama about +Y: a target whose centre column must be +X uses yaw = pi/2.
Real3 equirectDirection(Real u, Real v, Real yaw) {
  Real longitude = kPi * (Real(1) - Real(2) * u) + yaw;
  Real latitude = kPi * (Real(0.5) - v);
  Real c = cos(latitude);
  return Real3(sin(longitude) * c, sin(latitude), cos(longitude) * c);
}

// The dome view: the whole upper hemisphere as an azimuthal equidistant fisheye (the
// talk's figures), zenith at the centre, the horizon on the inscribed circle, azimuth 0
// (-Z) at the top and 90° (+X) to the right. Outside the circle: below the horizon,
// continued to the nadir at the corners' distance (r up to sqrt(2)).
Real3 domeDirection(Real s, Real t) {
  Real x = Real(2) * s - Real(1);
  Real y = Real(1) - Real(2) * t;
  Real r = sqrt(x * x + y * y);
  Real elevation = Real(0.5) * kPi * (Real(1) - min(r, Real(2)));
  Real azimuth = (r > Real(0)) ? atan(x, y) : Real(0);
  Real c = cos(elevation);
  return Real3(sin(azimuth) * c, sin(elevation), -cos(azimuth) * c);
}

#endif  // AOAS_PROJECTION_GLSL
