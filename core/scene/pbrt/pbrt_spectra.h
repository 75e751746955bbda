// pbrt-v4 is spectral and pivol renders RGB: the RGB that stands for a pbrt-v4 spectrum.
// A spectrum is tabulated (wavelength in nm, value pairs, linear between them and zero outside
// them, as pbrt-v4's PiecewiseLinearSpectrum) or a blackbody; its CIE 1931 XYZ comes from the
// analytic colour-matching functions of Wyman, Sloan and Shirley 2013 ("Simple analytic
// approximations to the CIE XYZ color matching functions", JCGT 2(2), the multi-lobe fit of
// eq. 2-3), integrated from 360 to 830 nm in 1-nm steps as pbrt-v4 does, and XYZ turns into
// linear sRGB by the sRGB standard's matrix (IEC 61966-2-1).
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

using TabulatedSpectrum = std::vector<std::pair<double, double>>;  // (nm, value), increasing nm

// CIE 1931 XYZ of a spectrum, normalised so that a flat spectrum of 1 has Y = 1.
Vec3 cie_xyz(const TabulatedSpectrum& spectrum);

// Light: the spectrum's colour at luminance 1, the photometric normalisation pbrt-v4 applies to
// the "L" and "I" of its lights (lights.cpp: scale /= SpectrumToPhotometric(L)), so the light's
// `scale` alone sets its luminance. Linear sRGB, which is what pbrt-v4's RGB film with its
// default "cie1931" sensor writes.
RGB emission_rgb(const TabulatedSpectrum& spectrum);

// A reflectance, albedo or coefficient: its colour under an equal-energy light, adapted to
// sRGB's D65 white by the Bradford transform, so a flat spectrum keeps its value in every
// channel (pbrt-v4 renders with the spectrum at each wavelength; pivol with these three).
RGB coefficient_rgb(const TabulatedSpectrum& spectrum);

// Planck's law at `kelvin`, tabulated from 360 to 830 nm and scaled to a peak of 1 (pbrt-v4's
// BlackbodySpectrum).
TabulatedSpectrum blackbody_spectrum(double kelvin);

// The index of refraction at the d line (587.6 nm) of the glasses pbrt-v4 names ("glass-BK7",
// ...) that pivol knows, or nothing.
std::optional<double> named_glass_ior(const std::string& name);
std::vector<std::string> named_glass_names();

}  // namespace pivol
