#!/usr/bin/python3
"""Writes a clear-sky environment map (an equirectangular EXR for pivol's `environment` light)
from the closed-form model of Preetham, Shirley and Smits, "A Practical Analytic Model for
Daylight", SIGGRAPH 1999: the Perez et al. sky-luminance distribution with the paper's
turbidity fits for luminance Y and chromaticity x, y (their Appendix A.2, eqs. and tables
as quoted in the comments below), converted from CIE xyY to linear Rec. 709 RGB.

The sun itself is left out of the map: scenes add it as a `directional` light towards the
same direction (the tool prints it), which every integrator samples exactly; a 0.53-degree
disk in the map would be found only by the map's importance sampling, and pi-wkb's multiple
scattering follows delta lights alone. Below the horizon, where the sky model is undefined,
lies a Lambertian ground of albedo --ground-albedo (0 for none) lit by this sky and the sun:
L = albedo (E_sky + E_sun sin(elevation)) / pi, E_sky the map's own horizontal irradiance per
channel, the sun taken as white.

Map convention (docs/scene-format.md): +y is up (the top row), the left edge looks along +z,
the centre column along -z. With --equal-area, pbrt-v4's square layout instead (for a scene
that pbrt-v4 reads too), its +z turned to this +y. Texels hold luminance-weighted RGB in kcd/m^2 (the model's unit)
times --scale. The tool also prints an estimate of the sun's direct-normal illuminance, from
the IES clear-sky formula E = 127.5 klux * exp(-0.21 m) (m = 1 / sin(elevation), the air mass;
IES Lighting Handbook), and the scale that puts the sky in units where that sun has E = pi (the
cloud scenes' sun). Needs Debian's python3-numpy and python3-openimageio.

    tools/make_sky.py scenes/sky_preetham.exr --sun 0.3 1 0.2 --turbidity 3 --width 256
"""
import argparse
import math
import sys

import numpy as np
import OpenImageIO as oiio


def perez(theta, gamma, c):
    """Perez et al.'s F(theta, gamma) = (1 + A e^(B / cos theta)) (1 + C e^(D gamma) + E cos^2 gamma)."""
    a, b, cc, d, e = c
    return (1.0 + a * np.exp(b / np.cos(theta))) * (1.0 + cc * np.exp(d * gamma) + e * np.cos(gamma) ** 2)


def perez_coefficients(t):
    """Preetham et al. 1999, Appendix A.2: the distribution coefficients as linear fits in turbidity."""
    y = (0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771, -0.0670 * t + 0.3703)
    x = (-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989, -0.0033 * t + 0.0452)
    yc = (-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537, -0.0109 * t + 0.0529)
    return y, x, yc


def zenith(t, theta_s):
    """Zenith luminance (kcd/m^2) and chromaticity, Preetham et al. 1999, Appendix A.2."""
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * theta_s)
    y_z = (4.0453 * t - 4.9710) * math.tan(chi) - 0.2155 * t + 2.4192
    tv = np.array([t * t, t, 1.0])
    sv = np.array([theta_s**3, theta_s**2, theta_s, 1.0])
    mx = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                   [0.11693, -0.21196, 0.06052, 0.25886]])
    my = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                   [0.15346, -0.26756, 0.06670, 0.26688]])
    return y_z, tv @ mx @ sv, tv @ my @ sv


def xyY_to_rec709(x, y, Y):
    """CIE xyY to linear Rec. 709 / sRGB primaries (D65), the primaries of RGB::luminance."""
    X = x / y * Y
    Z = (1.0 - x - y) / y * Y
    m = np.array([[3.2404542, -1.5371385, -0.4985314], [-0.9692660, 1.8760108, 0.0415560],
                  [0.0556434, -0.2040259, 1.0572252]])
    return np.einsum("ij,j...->...i", m, np.stack([X, Y, Z]))


def sky_map(width, sun, turbidity):
    """The map's texels (height x width x 3), each the model at its cell's centre direction."""
    height = width // 2
    theta = (np.arange(height) + 0.5) / height * math.pi
    phi = (np.arange(width) + 0.5) / width * 2.0 * math.pi
    theta, phi = np.meshgrid(theta, phi, indexing="ij")
    d = np.stack([-np.sin(theta) * np.sin(phi), np.cos(theta), np.sin(theta) * np.cos(phi)], axis=-1)
    return sky_radiance(d, theta, sun, turbidity), theta


def equal_area_directions(size):
    """The centre directions of a size x size equal-area octahedral map (Clarberg 2008, as pbrt-v4
    stores its maps and core/scene/equal_area_sphere.h reads them; row 0 is v = 0) in pbrt's light
    space, +z up, turned so that +z is this tool's +y: the light's "Rotate -90 1 0 0" in pbrt,
    "rotation": [1, 0, 0, -90] in pivol."""
    c = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    v, u = np.meshgrid(c, c, indexing="ij")
    up, vp = np.abs(u), np.abs(v)
    signed_distance = 1.0 - (up + vp)
    r = 1.0 - np.abs(signed_distance)
    phi = np.where(r == 0.0, 1.0, (vp - up) / np.where(r == 0.0, 1.0, r) + 1.0) * math.pi / 4.0
    z = np.copysign(1.0 - r * r, signed_distance)
    planar = r * np.sqrt(np.maximum(0.0, 2.0 - r * r))
    x, y = np.copysign(np.cos(phi), u) * planar, np.copysign(np.sin(phi), v) * planar
    return np.stack([x, z, -y], axis=-1)  # rotated by -90 degrees about x: (x, y, z) -> (x, z, -y)


def sky_radiance(d, theta, sun, turbidity):
    """The model's RGB along the unit directions d (... x 3, +y up) at zenith angles theta; zero
    below the horizon."""
    theta_s = math.acos(sun[1])
    gamma = np.arccos(np.clip(d @ sun, -1.0, 1.0))
    above = theta < 0.5 * math.pi
    th = np.where(above, theta, 0.0)  # the model is evaluated above the horizon only
    cy, cx, cyc = perez_coefficients(turbidity)
    y_z, x_z, yc_z = zenith(turbidity, theta_s)
    Y = y_z * perez(th, gamma, cy) / perez(0.0, theta_s, cy)
    x = x_z * perez(th, gamma, cx) / perez(0.0, theta_s, cx)
    y = yc_z * perez(th, gamma, cyc) / perez(0.0, theta_s, cyc)
    rgb = np.maximum(xyY_to_rec709(x, y, Y), 0.0)  # out-of-gamut blues clipped at zero
    rgb[~above] = 0.0
    return rgb


def horizontal_irradiance(rgb, theta):
    """int L cos(theta) dw over the upper hemisphere of the piecewise-constant map, per channel."""
    height, width = theta.shape
    rows = np.arange(height)
    solid_angle = 2.0 * math.pi / width * (np.cos(math.pi * rows / height) - np.cos(math.pi * (rows + 1) / height))
    cosine = np.maximum(np.cos(theta[:, 0]), 0.0)
    return np.einsum("yxc,y->c", rgb, solid_angle * cosine)


def direct_normal_illuminance(sun):
    """The sun's direct-normal illuminance in klux, IES clear sky: 127.5 exp(-0.21 m), m = 1/sin(elevation)."""
    return 127.5 * math.exp(-0.21 / sun[1])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("output", help="the EXR to write")
    p.add_argument("--sun", nargs=3, type=float, default=[0.3, 1.0, 0.2],
                   help="direction towards the sun (normalised here; must be above the horizon, y > 0)")
    p.add_argument("--turbidity", type=float, default=3.0, help="Linke turbidity T in [1.7, 10]: 2 very clear, 3 clear")
    p.add_argument("--width", type=int, default=256, help="texels across (height = width / 2)")
    p.add_argument("--scale", type=float, default=1.0, help="multiplies every texel (kcd/m^2 at 1)")
    p.add_argument("--ground-albedo", type=float, default=0.2, help="albedo of the ground below the horizon")
    p.add_argument("--half", action="store_true", help="store half floats (default float)")
    p.add_argument("--equal-area", action="store_true",
                   help="write a width/2 x width/2 equal-area octahedral map (pbrt-v4's layout) instead")
    a = p.parse_args()
    sun = np.array(a.sun) / np.linalg.norm(a.sun)
    if not (sun[1] > 0.0):
        sys.exit("make_sky.py: --sun must point above the horizon (y > 0)")
    if not (1.7 <= a.turbidity <= 10.0):
        sys.exit("make_sky.py: --turbidity must lie in [1.7, 10], the range of the model's fits")
    if a.width < 2 or a.width % 2:
        sys.exit("make_sky.py: --width must be even and at least 2")
    if not (0.0 <= a.ground_albedo <= 1.0):
        sys.exit("make_sky.py: --ground-albedo must lie in [0, 1]")
    rgb, theta = sky_map(a.width, sun, a.turbidity)
    e_sun = direct_normal_illuminance(sun)
    ground = a.ground_albedo * (horizontal_irradiance(rgb, theta) + e_sun * sun[1]) / math.pi
    if a.equal_area:
        d = equal_area_directions(a.width // 2)
        rgb = sky_radiance(d, np.arccos(np.clip(d[..., 1], -1.0, 1.0)), sun, a.turbidity)
        rgb[d[..., 1] <= 0.0] = ground
    else:
        rgb[theta >= 0.5 * math.pi] = ground
    rgb = np.ascontiguousarray(rgb * a.scale, dtype=np.float32)
    spec = oiio.ImageSpec(rgb.shape[1], rgb.shape[0], 3, "half" if a.half else "float")
    spec.attribute("compression", "zip")
    spec.attribute("pivol:sky", f"Preetham 1999, turbidity {a.turbidity}, sun {sun.tolist()}, "
                   f"ground albedo {a.ground_albedo}, scale {a.scale}")
    out = oiio.ImageOutput.create(a.output)
    if not out or not out.open(a.output, spec) or not out.write_image(rgb) or not out.close():
        sys.exit("make_sky.py: cannot write " + a.output + ": " + oiio.geterror())
    elevation = math.asin(sun[1])
    print(f"sun: to_light {sun.round(6).tolist()}, elevation {math.degrees(elevation):.2f} deg; "
          f"direct-normal illuminance about {e_sun:.1f} klux (IES clear sky); "
          f"scale for a sun of E = pi: {math.pi / e_sun:.6g}")


if __name__ == "__main__":
    main()
