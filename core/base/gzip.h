// gzip data (RFC 1952) through zlib: pbrt-v4 scenes and meshes are often shipped gzipped.
#pragma once
#include <string>

namespace pivol {

// Whether `bytes` start with gzip's magic number.
bool is_gzip(const std::string& bytes);

// The inflated data. Throws std::runtime_error for damaged or truncated data, and for data that
// would inflate past half the memory available (a "gzip bomb"), before that memory is used.
std::string gunzip(const std::string& bytes);

}  // namespace pivol
