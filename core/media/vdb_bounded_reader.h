// A reader of an OpenVDB file that refuses every read past an end it is given, so that a
// length or count read from a damaged file is checked before anything trusts it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace pivol {

// What a read is of, for its error message: a string, or a function that makes one, called only
// when a message needs it (a tree's walk describes each read of each of its nodes).
template <typename What>
std::string text_of(const What& what) {
    if constexpr (std::is_invocable_v<const What&>)
        return what();
    else
        return std::string(what);
}

// Reads a file front to back, refusing every read that would pass `m_end` (the file's end, or
// a grid's end once inside it).
class BoundedReader {
public:
    explicit BoundedReader(const std::string& path)
        : m_in(path, std::ios::binary), m_size(std::filesystem::file_size(path)), m_end(m_size) {
        if (!m_in) throw std::runtime_error("cannot open the file");
    }
    uint64_t position() const { return m_pos; }
    uint64_t size() const { return m_size; }
    void set_end(uint64_t end) { m_end = end; }

    template <typename What>
    void need(uint64_t bytes, const What& what) const {
        if (m_pos > m_end || bytes > m_end - m_pos)
            throw std::runtime_error(
                text_of(what) + " at byte " + std::to_string(m_pos) + " needs " + std::to_string(bytes) +
                " bytes but only " + std::to_string(m_pos > m_end ? 0 : m_end - m_pos) + " remain" +
                (m_end == m_size ? " in the file (" + std::to_string(m_size) + " bytes; truncated?)" : " in its grid"));
    }
    template <typename T, typename What>
    T read(const What& what) {
        need(sizeof(T), what);
        T value;
        m_in.read(reinterpret_cast<char*>(&value), sizeof(T));
        if (!m_in) throw std::runtime_error("cannot read " + text_of(what) + " at byte " + std::to_string(m_pos));
        m_pos += sizeof(T);
        return value;
    }
    template <typename What>
    void read_bytes(void* out, uint64_t bytes, const What& what) {
        need(bytes, what);
        m_in.read(static_cast<char*>(out), std::streamsize(bytes));
        if (!m_in) throw std::runtime_error("cannot read " + text_of(what) + " at byte " + std::to_string(m_pos));
        m_pos += bytes;
    }
    std::string read_string(const std::string& what) {
        const uint32_t length = read<uint32_t>("the length of " + what);
        need(length, what);
        std::string s(length, '\0');
        m_in.read(s.data(), length);
        m_pos += length;
        return s;
    }
    template <typename What>
    void skip(uint64_t bytes, const What& what) {
        need(bytes, what);
        // Short skips (a tree's many small chunks) through the stream's buffer: a seek would
        // drop the buffer and read it again each time.
        if (bytes > k_short_skip) return seek(m_pos + bytes, what);
        m_in.ignore(std::streamsize(bytes));
        if (!m_in) throw std::runtime_error("cannot read " + text_of(what) + " at byte " + std::to_string(m_pos));
        m_pos += bytes;
    }
    template <typename What>
    void seek(uint64_t offset, const What& what) {
        if (offset > m_size)
            throw std::runtime_error(text_of(what) + " points to byte " + std::to_string(offset) +
                                     ", past the end of the file (" + std::to_string(m_size) + " bytes; truncated?)");
        m_in.clear();
        m_in.seekg(std::streamoff(offset));
        m_pos = offset;
    }

private:
    static constexpr uint64_t k_short_skip = 1 << 16;
    std::ifstream m_in;
    uint64_t m_size, m_end;
    uint64_t m_pos = 0;
};

}  // namespace pivol
