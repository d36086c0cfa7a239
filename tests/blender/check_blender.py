# A real consumer of `aoas export --target blender`: Blender's own renderer (Cycles, on the CPU)
# looks the exported equirect EXR up through a World > Environment Texture (Equirectangular)
# node, and a camera aimed at the sun -- a direction this script computes itself from the style's
# azimuth/elevation -- must see the sun disk at the centre of its image. Also checks the sidecar's
# sun directions.
#
# Run inside Blender (run.sh does this):
#   blender -b --factory-startup --python-exit-code 1 --python check_blender.py -- AOAS WORK REPORT
# AOAS is the aoas binary, WORK an empty scratch folder, REPORT a file that receives one line per
# check (Blender's own output goes elsewhere). Exits 1 when any check fails.
#
# Conventions used (independent of the exporter's code):
# - Style frame (docs/style-format.md): right-handed, +Y up, azimuth 0 = -Z (forward), azimuth
#   90 = +X; d = (sin az cos el, sin el, -cos az cos el).
# - Blender is right-handed and Z-up (-Y is "front" in its views). Style (x, y, z) is Blender
#   (x, -z, y): a +90 degree rotation about X, so no handedness flip: style +Y (up) -> Blender +Z,
#   style -Z (forward) -> Blender +Y, style +X -> Blender +X.
# - Cycles' equirect lookup (intern/cycles/kernel/camera/projection.h,
#   direction_to_equirectangular with range (-2 pi, pi, -pi, pi)): u = (atan2(y, x) - pi)/(-2 pi)
#   = 1/2 - atan2(y, x)/(2 pi), v = 1 - acos(z)/pi with v = 0 the image's bottom row, i.e.
#   acos(z)/pi from the top: the centre column is Blender +X, u = 0.25 is +Y. That formula is used
#   here only for a cross-check of the EXR itself; the key check is the render, where Blender does
#   the lookup.

import glob
import json
import math
import os
import subprocess
import sys

import bpy
import numpy as np
from mathutils import Vector

RES = 32            # render size (square), pixels
FOV_DEG = 20.0      # camera field of view
SAMPLES = 16        # Cycles samples per pixel (background only: cheap)
SIZE = 64           # aoas --size (equirect 2*SIZE x SIZE)
DISK_DEG = 2.5      # sun disk angular radius in the test styles (real sun 0.27)
CENTRE_TOL_PX = 2.0  # sun centroid within this many render pixels of the image centre
RATIO_MIN = 20.0    # sun render peak / away render peak
SIDECAR_TOL_DEG = 0.1

# (name, azimuth, elevation): high, near the horizon, behind the viewer (azimuth 160: +Z side).
CASES = [
    ("high", 30.0, 60.0),
    ("horizon", -60.0, 3.0),
    ("behind", 160.0, 20.0),
    ("behind-left", -150.0, 20.0),
]

argv = sys.argv[sys.argv.index("--") + 1:]
AOAS, WORK, REPORT = argv[0], argv[1], argv[2]
report = open(REPORT, "w")
failures = []


def say(line):
    report.write(line + "\n")
    report.flush()


def check(ok, line):
    say(("ok    " if ok else "FAIL  ") + line)
    if not ok:
        failures.append(line)


def style_dir(az, el):
    a, e = math.radians(az), math.radians(el)
    return (math.sin(a) * math.cos(e), math.sin(e), -math.cos(a) * math.cos(e))


def style_to_blender(d):
    # Blender is right-handed Z-up; style (x, y, z) is Blender (x, -z, y) (a rotation about X).
    return (d[0], -d[2], d[1])


def angle_deg(a, b):
    na = math.sqrt(sum(x * x for x in a))
    nb = math.sqrt(sum(x * x for x in b))
    c = sum(x * y for x, y in zip(a, b)) / (na * nb)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def fmt(v):
    return "(" + ", ".join("%.4f" % x for x in v) + ")"


def load_pixels(path):
    """Luminance of an image as a (rows, cols) array, row 0 = the image's TOP row."""
    img = bpy.data.images.load(path, check_existing=False)
    w, h = img.size
    buf = np.empty(w * h * img.channels, dtype=np.float32)
    img.pixels.foreach_get(buf)  # Blender stores rows bottom-up
    px = buf.reshape(h, w, img.channels)[::-1]
    bpy.data.images.remove(img)
    return 0.2126 * px[..., 0] + 0.7152 * px[..., 1] + 0.0722 * px[..., 2]


def centroid(lum):
    """Brightness-weighted centroid (x right, y down, pixel centres at i + 0.5) of the pixels
    brighter than half the peak."""
    peak = float(lum.max())
    w = np.where(lum > 0.5 * peak, lum - 0.5 * peak, 0.0)
    ys, xs = np.indices(lum.shape)
    s = float(w.sum())
    return float((w * (xs + 0.5)).sum() / s), float((w * (ys + 0.5)).sum() / s), peak


# --- the scene: an empty file, Cycles on the CPU, a world shader and a camera -----------------
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = SAMPLES
scene.cycles.use_adaptive_sampling = False
scene.cycles.use_denoising = False
scene.cycles.pixel_filter_type = "BOX"
scene.cycles.filter_width = 1.0
scene.render.resolution_x = RES
scene.render.resolution_y = RES
scene.render.resolution_percentage = 100
scene.render.film_transparent = False
scene.render.use_persistent_data = False
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.color_mode = "RGB"
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
scene.view_settings.exposure = 0.0

world = bpy.data.worlds.new("aoas")
world.use_nodes = True
nodes = world.node_tree.nodes
nodes.clear()
env = nodes.new("ShaderNodeTexEnvironment")
env.projection = "EQUIRECTANGULAR"
env.interpolation = "Linear"
bg = nodes.new("ShaderNodeBackground")
out = nodes.new("ShaderNodeOutputWorld")
world.node_tree.links.new(env.outputs["Color"], bg.inputs["Color"])
world.node_tree.links.new(bg.outputs["Background"], out.inputs["Surface"])
scene.world = world

cam_data = bpy.data.cameras.new("cam")
cam_data.lens_unit = "FOV"
cam_data.sensor_fit = "AUTO"
cam_data.angle = math.radians(FOV_DEG)
cam = bpy.data.objects.new("cam", cam_data)
scene.collection.objects.link(cam)
scene.camera = cam
cam.rotation_mode = "QUATERNION"
cam.location = (0.0, 0.0, 0.0)


def render(direction, path):
    # A Blender camera looks down its local -Z with local +Y up.
    cam.rotation_quaternion = Vector(direction).to_track_quat("-Z", "Y")
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    return load_pixels(path)


for name, az, el in CASES:
    tag = "%s (az %g, el %g)" % (name, az, el)
    case_dir = os.path.join(WORK, name)
    os.makedirs(os.path.join(case_dir, "out"))
    style = {
        "format": "aoas-style",
        "version": 1,
        "name": "blender-" + name,
        "sun": {"azimuthDeg": az, "elevationDeg": el,
                "disk": {"visible": True, "angularRadiusDeg": DISK_DEG, "limbDarkening": 0.0}},
        "clouds": {"coverage": 0.0},
    }
    style_path = os.path.join(case_dir, "style.json")
    with open(style_path, "w") as f:
        json.dump(style, f, indent=2)
    cmd = [AOAS, "export", style_path, "--target", "blender", "-o", os.path.join(case_dir, "out"),
           "--size", str(SIZE), "--backend", "cpu", "--force"]
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if res.returncode != 0:
        check(False, "%s: aoas export failed (exit %d): %s\n%s" % (tag, res.returncode, " ".join(cmd),
                                                                  res.stdout))
        continue
    exrs = glob.glob(os.path.join(case_dir, "out", "*_equirect.exr"))
    sidecars = glob.glob(os.path.join(case_dir, "out", "*.aoas.json"))
    if len(exrs) != 1 or len(sidecars) != 1:
        check(False, "%s: expected one *_equirect.exr and one *.aoas.json, got %s" %
              (tag, sorted(os.listdir(os.path.join(case_dir, "out")))))
        continue
    exr, sidecar = exrs[0], sidecars[0]

    sun_style = style_dir(az, el)
    sun_blender = style_to_blender(sun_style)

    # 1. Blender renders the world through its Environment Texture node.
    env.image = bpy.data.images.load(exr, check_existing=False)
    toward = render(sun_blender, os.path.join(case_dir, "toward.exr"))
    away_dir = style_to_blender(style_dir(az + 180.0, el))
    away = render(away_dir, os.path.join(case_dir, "away.exr"))
    bpy.data.images.remove(env.image)

    cx, cy, peak = centroid(toward)
    dx, dy = cx - RES / 2.0, cy - RES / 2.0
    off_px = math.hypot(dx, dy)
    px_deg = FOV_DEG / RES
    iy, ix = np.unravel_index(int(np.argmax(toward)), toward.shape)
    check(off_px <= CENTRE_TOL_PX,
          "%s: render: sun centroid at (%.2f, %.2f) px, %.2f px (%.2f deg) from the centre "
          "(%.1f, %.1f) of the %dx%d image (tolerance %.1f px); brightest pixel (%d, %d)" %
          (tag, cx, cy, off_px, off_px * px_deg, RES / 2.0, RES / 2.0, RES, RES, CENTRE_TOL_PX,
           ix, iy))
    away_peak = float(away.max())
    ratio = peak / max(away_peak, 1e-30)
    check(ratio >= RATIO_MIN,
          "%s: render: peak toward the sun %.4g vs away from it %.4g: ratio %.1f (need >= %g)" %
          (tag, peak, away_peak, ratio, RATIO_MIN))

    # 2. Cross-check of the EXR itself through Cycles' equirect formula (not a render).
    lum = load_pixels(exr)
    h, w = lum.shape
    ex, ey, _ = centroid(lum)
    u, v_top = ex / w, ey / h
    phi = math.pi - 2.0 * math.pi * u        # inverse of u = 1/2 - atan2(y, x)/(2 pi)
    theta = math.pi * v_top                  # acos(z) / pi from the top row
    seen = (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta))
    err = angle_deg(seen, sun_blender)
    tol = 360.0 / w
    check(err <= tol,
          "%s: EXR cross-check: disk centroid at (%.2f, %.2f) px of %dx%d -> Blender %s via "
          "Cycles' direction_to_equirectangular, %.2f deg from the expected %s (tolerance %.2f deg "
          "= one EXR pixel)" % (tag, ex, ey, w, h, fmt(seen), err, fmt(sun_blender), tol))

    # 3. The sidecar's sun, in the style frame and in Blender's axes.
    with open(sidecar) as f:
        meta = json.load(f)
    for key, want, frame in (("direction", sun_style, "style frame"),
                             ("directionEngine", sun_blender, "Blender axes, Z up: style (x, -z, y)")):
        got = meta.get("sun", {}).get(key)
        if got is None:
            check(False, "%s: sidecar: no sun.%s in %s" % (tag, key, os.path.basename(sidecar)))
            continue
        a = angle_deg(got, want)
        check(a <= SIDECAR_TOL_DEG,
              "%s: sidecar sun.%s (%s): expected %s, got %s: %.3f deg apart (tolerance %g deg)" %
              (tag, key, frame, fmt(want), fmt(got), a, SIDECAR_TOL_DEG))

if failures:
    say("blender_consumer: %d check(s) FAILED" % len(failures))
else:
    say("blender_consumer: all checks passed")
report.close()
sys.exit(1 if failures else 0)
