// Denoised outputs.
#include "apps/denoised_image.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "core/base/error.h"

namespace pivol {

namespace fs = std::filesystem;

std::string denoised_path(const std::string& path) {
    const fs::path p(path);
    return (p.parent_path() / (p.stem().string() + ".denoised" + p.extension().string())).string();
}

namespace {

// The denoiser's features, 7 a pixel: albedo RGB, normal XYZ, depth.
Planes feature_planes(const std::vector<float>& albedo, const std::vector<float>& normal,
                      const std::vector<float>& depth, int w, int h) {
    Planes features(w, h, 7);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        for (int c = 0; c < 3; ++c) {
            features.values[i * 7 + c] = albedo[i * 3 + c];
            features.values[i * 7 + 3 + c] = normal[i * 3 + c];
        }
        features.values[i * 7 + 6] = depth[i];
    }
    return features;
}

}  // namespace

DenoiserInput denoiser_input(const Film& film) {
    FeatureImages f = film.feature_images();
    const int w = film.width(), h = film.height();
    // A pixel with samples of one parity only (1 sample, or a render stopped early) lends its one
    // half to the other: the denoiser then sees no noise there and leaves it as it is.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint32_t n = film.count(x, y), even = film.features(x, y).even_count;
            if (even > 0 && even < n) continue;
            std::vector<float>&from = even > 0 ? f.even : f.odd, &to = even > 0 ? f.odd : f.even;
            std::vector<float>&from_variance = even > 0 ? f.even_variance : f.odd_variance,
            &to_variance = even > 0 ? f.odd_variance : f.even_variance;
            const size_t i = 3 * (size_t(y) * w + x);
            for (int c = 0; c < 3; ++c) {
                to[i + c] = from[i + c];
                to_variance[i + c] = from_variance[i + c];
            }
        }
    return {Planes(w, h, 3, std::move(f.even)), Planes(w, h, 3, std::move(f.odd)),
            Planes(w, h, 3, std::move(f.even_variance)), Planes(w, h, 3, std::move(f.odd_variance)),
            feature_planes(f.albedo, f.normal, f.depth, w, h)};
}

DenoiserInput read_denoiser_input(const std::string& path, const ImageRGB& image) {
    const ImageMetadata& metadata = image.metadata;
    if (metadata.count("samplesPerPixel") && std::get_if<int>(&metadata.at("samplesPerPixel")) &&
        std::get<int>(metadata.at("samplesPerPixel")) < 2)
        throw InputError(path, "samplesPerPixel",
                         "the image holds fewer than 2 samples per pixel; the denoiser needs an even- and an "
                         "odd-indexed sample in every pixel");
    const int w = image.width, h = image.height;
    auto layer = [&](const std::string& prefix, const std::string& channels, int count) {
        std::vector<std::string> names;
        for (const char c : channels) names.push_back(prefix + c);
        for (const std::string& name : names)
            if (!has_exr_channel(path, name))
                throw InputError(path, name,
                                 "the image has no channel " + name +
                                     ": denoising reads the feature buffers (render it with --aovs or film.aovs)");
        return Planes(w, h, count, read_exr_float_channels(path, names));
    };
    return {layer("even.", "RGB", 3), layer("odd.", "RGB", 3), layer("even.variance.", "RGB", 3),
            layer("odd.variance.", "RGB", 3),
            feature_planes(layer("albedo.", "RGB", 3).values, layer("normal.", "XYZ", 3).values,
                           layer("", "Z", 1).values, w, h)};
}

DenoisedImage denoise(const DenoiserInput& input, ImageMetadata metadata) {
    const auto start = std::chrono::steady_clock::now();
    DenoisedImage denoised{nfor_denoise(input), 0.0, std::move(metadata)};
    denoised.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    denoised.metadata["pivol:denoiser"] = nfor_description();
    denoised.metadata["pivol:denoiseSeconds"] = float(denoised.seconds);
    return denoised;
}

DenoisedImage write_denoised(const DenoiserInput& input, const DenoisedOutputs& outputs, ImageMetadata metadata) {
    DenoisedImage denoised = denoise(input, std::move(metadata));
    const Planes& image = denoised.image;
    write_exr(outputs.exr, image.width, image.height, {{"", &image.values}}, denoised.metadata);
    if (!outputs.png.empty()) write_png(outputs.png, image.width, image.height, image.values, outputs.exposure);
    return denoised;
}

}  // namespace pivol
