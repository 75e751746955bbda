// Typed, located access to one JSON object of a scene file. Every read records the key, and
// finish() rejects any key that was never read, so a typo is an error rather than a silently
// ignored setting (as pbrt's ReportUnused). All errors carry the file and the JSON pointer.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/color.h"
#include "core/base/error.h"
#include "core/base/math.h"

namespace pivol {

using Json = nlohmann::json;

class JsonReader {
public:
    JsonReader(const Json& object, std::string file, std::string pointer);

    bool has(const std::string& key) const;
    // The value itself (marked as read), for shapes the typed reads do not cover.
    const Json& raw(const std::string& key);
    JsonReader object(const std::string& key);
    std::vector<JsonReader> array_of_objects(const std::string& key);

    double number(const std::string& key, std::optional<double> fallback = {}, double min = -k_infinity,
                  double max = k_infinity);
    // Strictly positive number.
    double positive(const std::string& key, std::optional<double> fallback = {});
    int integer(const std::string& key, std::optional<int> fallback, long min, long max);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, std::optional<std::string> fallback = {});
    // One of `choices`; the error lists them.
    std::string choice(const std::string& key, const std::vector<std::string>& choices,
                       std::optional<std::string> fallback = {});
    // Three numbers, or one number meaning all three channels.
    RGB rgb(const std::string& key, std::optional<RGB> fallback = {}, double min = 0.0);
    Vec3 vec3(const std::string& key, std::optional<Vec3> fallback = {});
    Vec3 unit_vec3(const std::string& key, std::optional<Vec3> fallback = {});

    // Throws for every key present but never read.
    void finish() const;

    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    std::string pointer(const std::string& key) const;
    const std::string& file() const { return m_file; }
    const Json& json() const { return *m_json; }

private:
    const Json& require(const std::string& key) const;
    double to_number(const Json& value, const std::string& ptr) const;

    const Json* m_json;
    std::string m_file;
    std::string m_pointer;
    std::set<std::string> m_read;
};

// Parses JSON text; a syntax error becomes an InputError naming the line and column.
Json parse_json_text(const std::string& text, const std::string& file);

}  // namespace pivol
