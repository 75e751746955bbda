// Tokens of pbrt-v4 scene files, and reading (gzipped) scene files.
#include "core/scene/pbrt/pbrt_tokenizer.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/base/error.h"
#include "core/base/gzip.h"
#include "core/base/input_file.h"

namespace pivol {

namespace {

// The offset of the first byte of `text` that is not well-formed UTF-8 (RFC 3629: no overlong
// forms, no surrogates, nothing above U+10FFFF), or npos. The scene's names and files become
// JSON strings, which must be UTF-8.
size_t first_invalid_utf8(const std::string& text) {
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        if (length == 0 || i + length > text.size()) return i;
        unsigned code = length == 1 ? c : c & (0x7F >> length);
        for (int k = 1; k < length; ++k) {
            const unsigned char d = static_cast<unsigned char>(text[i + k]);
            if ((d >> 6) != 0x2) return i;
            code = (code << 6) | (d & 0x3F);
        }
        static constexpr unsigned k_smallest[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (code < k_smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
        i += length;
    }
    return std::string::npos;
}

}  // namespace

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
    if (const size_t bad = first_invalid_utf8(text); bad != std::string::npos)
        throw InputError(m_file, "",
                         where.text() + ": the string is not valid UTF-8 (byte " + std::to_string(bad + 1) +
                             " of it, " + std::to_string(static_cast<unsigned char>(text[bad])) + ")");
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

std::string read_pbrt_file(const std::string& path) {
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the scene file " + *problem);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    if (!is_gzip(bytes)) return bytes;
    try {
        return gunzip(bytes);
    } catch (const std::runtime_error& e) {
        throw InputError(path, "", e.what());
    }
}

}  // namespace pivol
