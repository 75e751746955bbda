// EXR files on OpenEXR: pivol's float RGB layers, its exact uint channels and header
// attributes, and any EXR's channels as texels. OpenEXR reports damage by throwing its own
// exceptions; everything here throws std::runtime_error instead. (read_exr_raw_channels,
// has_exr_channel and read_exr_float_channels of image_io.h live in exr_file.cpp too.)
#pragma once
#include <string>
#include <vector>

#include "core/image/image_io.h"

namespace pivol {

// Writes `path` itself, ZIP-compressed (as OpenImageIO wrote pivol's files): FLOAT channels
// for the layers, UINT channels for the raw words. Throws the reason, without the path.
void write_exr_file(const std::string& path, int width, int height, const std::vector<ImageLayer>& layers,
                    const ImageMetadata& metadata, const std::vector<RawChannel>& raw);

// What read_exr returns, for an EXR file.
ImageRGB read_exr_rgb(const std::string& path, const std::string& layer);
// Every channel, R, G, B and A first (as OpenImageIO orders them), then the others by name.
ImageTexels read_exr_texels(const std::string& path);

}  // namespace pivol
