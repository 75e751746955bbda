// Tokens of pbrt-v4 scene files, and reading (gzipped) scene files.
#include "core/scene/pbrt/pbrt_tokenizer.h"

#include <zlib.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/base/error.h"
#include "core/base/input_file.h"
#include "core/base/memory_budget.h"

namespace pivol {

PbrtTokenizer::PbrtTokenizer(std::string text, std::string file) : m_text(std::move(text)), m_file(std::move(file)) {}

std::optional<PbrtToken> PbrtTokenizer::next() {
    if (m_peeked) {
        std::optional<PbrtToken> token = std::move(*m_peeked);
        m_peeked.reset();
        return token;
    }
    return scan();
}

const std::optional<PbrtToken>& PbrtTokenizer::peek() {
    if (!m_peeked) m_peeked = scan();
    return *m_peeked;
}

char PbrtTokenizer::advance() {
    const char c = m_text[m_pos++];
    if (c == '\n') {
        ++m_line;
        m_column = 1;
    } else {
        ++m_column;
    }
    return c;
}

void PbrtTokenizer::skip_space_and_comments() {
    while (m_pos < m_text.size()) {
        const char c = m_text[m_pos];
        if (c == '#') {
            while (m_pos < m_text.size() && m_text[m_pos] != '\n') advance();
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            advance();
        } else {
            return;
        }
    }
}

std::optional<PbrtToken> PbrtTokenizer::scan() {
    skip_space_and_comments();
    if (m_pos >= m_text.size()) return std::nullopt;
    const PbrtLocation where{m_file, m_line, m_column};
    const char c = m_text[m_pos];
    if (c == '[' || c == ']') {
        advance();
        return PbrtToken{c == '[' ? PbrtToken::Kind::open_bracket : PbrtToken::Kind::close_bracket, std::string(1, c),
                         where};
    }
    if (c == '"') return scan_string(where);
    const bool number_start = std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
    if (!number_start && !std::isalpha(static_cast<unsigned char>(c)) && c != '_')
        throw InputError(m_file, "",
                         where.text() + ": unexpected character '" + std::string(1, c) + "' (byte " +
                             std::to_string(static_cast<unsigned char>(c)) + ")");
    std::string word;
    while (m_pos < m_text.size()) {
        const char d = m_text[m_pos];
        if (std::isspace(static_cast<unsigned char>(d)) || d == '"' || d == '[' || d == ']' || d == '#') break;
        word += advance();
    }
    return PbrtToken{number_start ? PbrtToken::Kind::number : PbrtToken::Kind::word, word, where};
}

PbrtToken PbrtTokenizer::scan_string(PbrtLocation where) {
    advance();  // the opening quote
    std::string text;
    while (true) {
        if (m_pos >= m_text.size() || m_text[m_pos] == '\n')
            throw InputError(m_file, "", where.text() + ": the string does not end on its line (a \" is missing)");
        const char c = advance();
        if (c == '"') break;
        if (c != '\\') {
            text += c;
            continue;
        }
        if (m_pos >= m_text.size()) continue;  // reported as unterminated above
        const char e = advance();
        static const std::string k_from = "bfnrt\\'\"", k_to = "\b\f\n\r\t\\'\"";
        const size_t which = k_from.find(e);
        if (which == std::string::npos)
            throw InputError(m_file, "",
                             PbrtLocation{m_file, m_line, m_column - 2}.text() + ": unknown escape \\" +
                                 std::string(1, e) + " in a string");
        text += k_to[which];
    }
    return PbrtToken{PbrtToken::Kind::string, text, where};
}

double pbrt_number(const PbrtToken& t, const std::string& directive) {
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (t.kind != PbrtToken::Kind::number || end != t.text.c_str() + t.text.size() || !std::isfinite(v))
        throw InputError(t.where.file, "",
                         t.where.text() + ": " + directive + ": \"" + t.text + "\" is not a finite number");
    return v;
}

namespace {

bool gzipped(const std::string& bytes) {
    return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
           static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gunzip(const std::string& bytes, const std::string& path) {
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw InputError(path, "", "cannot start decompressing the gzip file");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = uInt(bytes.size());
    std::string text;
    char buffer[1 << 16];
    int status = Z_OK;
    // A small file may inflate without end (a "gzip bomb"): refused before memory runs out.
    const uint64_t limit = memory_available() / 2;
    while (status == Z_OK) {
        z.next_out = reinterpret_cast<Bytef*>(buffer);
        z.avail_out = sizeof buffer;
        status = inflate(&z, Z_NO_FLUSH);
        text.append(buffer, sizeof buffer - z.avail_out);
        if (status == Z_BUF_ERROR && z.avail_in == 0) break;
        if (text.size() > limit) {
            inflateEnd(&z);
            throw InputError(
                path, "",
                "the gzip data inflates to more than " + std::to_string(limit) + " bytes, half the memory available");
        }
    }
    const std::string message = z.msg ? z.msg : "";
    inflateEnd(&z);
    if (status != Z_STREAM_END)
        throw InputError(path, "",
                         "the gzip data is damaged or cut short" + (message.empty() ? "" : " (" + message + ")") +
                             " after " + std::to_string(text.size()) + " bytes of text");
    return text;
}

}  // namespace

std::string read_pbrt_file(const std::string& path) {
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the scene file " + *problem);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    return gzipped(bytes) ? gunzip(bytes, path) : bytes;
}

}  // namespace pivol
