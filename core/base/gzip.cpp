// gzip inflation through zlib's streaming interface.
#include "core/base/gzip.h"

#include <zlib.h>

#include <cstdint>
#include <stdexcept>

#include "core/base/memory_budget.h"

namespace pivol {

bool is_gzip(const std::string& bytes) {
    return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
           static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gunzip(const std::string& bytes) {
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw std::runtime_error("cannot start decompressing the gzip data");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = uInt(bytes.size());
    std::string text;
    char buffer[1 << 16];
    int status = Z_OK;
    const uint64_t limit = memory_available() / 2;
    while (status == Z_OK) {
        z.next_out = reinterpret_cast<Bytef*>(buffer);
        z.avail_out = sizeof buffer;
        status = inflate(&z, Z_NO_FLUSH);
        text.append(buffer, sizeof buffer - z.avail_out);
        if (status == Z_BUF_ERROR && z.avail_in == 0) break;
        if (text.size() > limit) {
            inflateEnd(&z);
            throw std::runtime_error("the gzip data inflates to more than " + std::to_string(limit) +
                                     " bytes, half the memory available");
        }
    }
    const std::string message = z.msg ? z.msg : "";
    inflateEnd(&z);
    if (status != Z_STREAM_END)
        throw std::runtime_error("the gzip data is damaged or cut short" +
                                 (message.empty() ? "" : " (" + message + ")") + " after " +
                                 std::to_string(text.size()) + " bytes");
    return text;
}

}  // namespace pivol
