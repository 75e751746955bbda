// PNG files on libpng's simplified API (png_image), which reports errors by return value
// rather than by longjmp, so no C++ object is ever jumped over.
#pragma once
#include <string>
#include <vector>

#include "core/image/image_io.h"

namespace pivol {

// Interleaved 8-bit RGB to `path` itself (image_io.cpp makes the write atomic). Throws the
// reason, without the path.
void write_png_file(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

// The channels as OpenImageIO names them (Y, Y A, R G B or R G B A), 8- or 16-bit values
// scaled to [0, 1]. Throws std::runtime_error with the reason (libpng names no file).
ImageTexels read_png_texels(const std::string& path);

}  // namespace pivol
