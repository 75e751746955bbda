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
