// pivol's side of libpivol_oiio.so (core/image/oiio/api.h): found beside the running
// executable and loaded on first use, so that only the processes that need OpenImageIO load it.
#pragma once
#include <string>

#include "core/image/image_io.h"
#include "core/image/oiio/api.h"

namespace pivol {

// The module's functions. Throws std::runtime_error naming `purpose` ("reading \"sky.hdr\"")
// and the module's path when it cannot be loaded.
const PivolOiioApi& oiio_module(const std::string& purpose);

// read_image_texels for the formats pivol does not read itself.
ImageTexels read_texels_with_oiio(const std::string& path);

}  // namespace pivol
