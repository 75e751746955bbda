// The words of a pbrt-v4 scene file (pbrt-v4's own tokenizer, src/pbrt/parser.cpp, is the
// reference): identifiers (directives, `true`, `false`), quoted strings, numbers and brackets,
// with `#` comments to the end of the line. Every token knows its file, line and column, so
// every error names them.
#pragma once
#include <optional>
#include <string>

namespace pivol {

struct PbrtLocation {
    std::string file;
    int line = 1, column = 1;
    std::string text() const { return "line " + std::to_string(line) + ", column " + std::to_string(column); }
};

struct PbrtToken {
    enum class Kind { word, string, number, open_bracket, close_bracket };
    Kind kind = Kind::word;
    std::string text;  // a string without its quotes, escapes resolved
    PbrtLocation where;
};

class PbrtTokenizer {
public:
    // `text` is the file's content (already decompressed), `file` its path for messages.
    PbrtTokenizer(std::string text, std::string file);

    // The next token, or nothing at the end of the file. Throws InputError for a string that
    // does not end on its line, an unknown escape, or a character no token starts with.
    std::optional<PbrtToken> next();
    // The next token without consuming it.
    const std::optional<PbrtToken>& peek();
    const std::string& file() const { return m_file; }

private:
    std::optional<PbrtToken> scan();
    PbrtToken scan_string(PbrtLocation where);
    void skip_space_and_comments();
    char advance();

    std::string m_text, m_file;
    size_t m_pos = 0;
    int m_line = 1, m_column = 1;
    std::optional<std::optional<PbrtToken>> m_peeked;
};

// A number token's value; an InputError naming `directive` for a token that is not a finite number.
double pbrt_number(const PbrtToken& t, const std::string& directive);

// The bytes of a scene file, gunzipped when they start with gzip's magic number (pbrt-v4
// reads `.pbrt.gz` files so). Throws InputError naming `path` when it cannot be read.
std::string read_pbrt_file(const std::string& path);

}  // namespace pivol
