// Typed, located JSON reads with unknown-key detection.
#include "core/base/json_reader.h"

#include <cmath>
#include <sstream>

namespace pivol {

namespace {
std::string escape_pointer_token(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}
std::string describe(const Json& v) {
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}
}  // namespace

JsonReader::JsonReader(const Json& object, std::string file, std::string pointer)
    : m_json(&object), m_file(std::move(file)), m_pointer(std::move(pointer)) {
    if (!object.is_object())
        throw InputError(m_file, m_pointer.empty() ? "/" : m_pointer, "expected an object, got " + describe(object));
}

std::string JsonReader::pointer(const std::string& key) const { return m_pointer + "/" + escape_pointer_token(key); }

void JsonReader::fail(const std::string& key, const std::string& message) const {
    throw InputError(m_file, key.empty() ? m_pointer : pointer(key), message);
}

bool JsonReader::has(const std::string& key) const { return m_json->contains(key); }

const Json& JsonReader::require(const std::string& key) const {
    auto it = m_json->find(key);
    if (it == m_json->end()) fail(key, "required field is missing");
    return *it;
}

const Json& JsonReader::raw(const std::string& key) {
    m_read.insert(key);
    return require(key);
}

JsonReader JsonReader::object(const std::string& key) {
    m_read.insert(key);
    return JsonReader(require(key), m_file, pointer(key));
}

std::vector<JsonReader> JsonReader::array_of_objects(const std::string& key) {
    m_read.insert(key);
    std::vector<JsonReader> out;
    if (!has(key)) return out;
    const Json& arr = (*m_json)[key];
    if (!arr.is_array()) fail(key, "expected an array of objects, got " + describe(arr));
    for (size_t i = 0; i < arr.size(); ++i) out.emplace_back(arr[i], m_file, pointer(key) + "/" + std::to_string(i));
    return out;
}

double JsonReader::to_number(const Json& value, const std::string& ptr) const {
    if (!value.is_number()) throw InputError(m_file, ptr, "expected a number, got " + describe(value));
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw InputError(m_file, ptr, "expected a finite number");
    return v;
}

double JsonReader::number(const std::string& key, std::optional<double> fallback, double min, double max) {
    m_read.insert(key);
    if (!has(key)) {
        if (fallback) return *fallback;
        fail(key, "required number is missing");
    }
    const double v = to_number((*m_json)[key], pointer(key));
    if (v < min || v > max) {
        std::ostringstream os;
        os << "value " << v << " is out of range [" << min << ", " << max << "]";
        fail(key, os.str());
    }
    return v;
}

double JsonReader::positive(const std::string& key, std::optional<double> fallback) {
    const double v = number(key, fallback);
    if (!(v > 0.0)) fail(key, "expected a positive number, got " + std::to_string(v));
    return v;
}

int JsonReader::integer(const std::string& key, std::optional<int> fallback, long min, long max) {
    m_read.insert(key);
    if (!has(key)) {
        if (fallback) return *fallback;
        fail(key, "required integer is missing");
    }
    const Json& v = (*m_json)[key];
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
        fail(key, "expected an integer, got " + describe(v));
    const double d = v.get<double>();
    if (d < double(min) || d > double(max))
        fail(key,
             "value " + describe(v) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return int(d);
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
    m_read.insert(key);
    if (!has(key)) return fallback;
    const Json& v = (*m_json)[key];
    if (!v.is_boolean()) fail(key, "expected true or false, got " + describe(v));
    return v.get<bool>();
}

std::string JsonReader::string(const std::string& key, std::optional<std::string> fallback) {
    m_read.insert(key);
    if (!has(key)) {
        if (fallback) return *fallback;
        fail(key, "required string is missing");
    }
    const Json& v = (*m_json)[key];
    if (!v.is_string()) fail(key, "expected a string, got " + describe(v));
    return v.get<std::string>();
}

std::string JsonReader::choice(const std::string& key, const std::vector<std::string>& choices,
                               std::optional<std::string> fallback) {
    const std::string v = string(key, fallback);
    for (const auto& c : choices)
        if (c == v) return v;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(key, "unknown value \"" + v + "\"; expected one of: " + list);
}

RGB JsonReader::rgb(const std::string& key, std::optional<RGB> fallback, double min) {
    m_read.insert(key);
    if (!has(key)) {
        if (fallback) return *fallback;
        fail(key, "required RGB value is missing");
    }
    const Json& v = (*m_json)[key];
    RGB out;
    if (v.is_number()) {
        out = RGB(to_number(v, pointer(key)));
    } else if (v.is_array() && v.size() == 3) {
        for (int i = 0; i < 3; ++i) out[i] = to_number(v[i], pointer(key) + "/" + std::to_string(i));
    } else {
        fail(key, "expected 3 numbers (or one number for all channels), got " + describe(v));
    }
    for (int i = 0; i < 3; ++i)
        if (out[i] < min)
            throw InputError(m_file, v.is_array() ? pointer(key) + "/" + std::to_string(i) : pointer(key),
                             "value " + std::to_string(out[i]) + " is below the minimum " + std::to_string(min));
    return out;
}

Vec3 JsonReader::vec3(const std::string& key, std::optional<Vec3> fallback) {
    m_read.insert(key);
    if (!has(key)) {
        if (fallback) return *fallback;
        fail(key, "required 3-vector is missing");
    }
    const Json& v = (*m_json)[key];
    if (!v.is_array() || v.size() != 3) fail(key, "expected 3 numbers, got " + describe(v));
    Vec3 out;
    for (int i = 0; i < 3; ++i) out[i] = to_number(v[i], pointer(key) + "/" + std::to_string(i));
    return out;
}

Vec3 JsonReader::unit_vec3(const std::string& key, std::optional<Vec3> fallback) {
    const Vec3 v = vec3(key, fallback);
    const double len = glm::length(v);
    if (!(len > 1e-30) || !std::isfinite(len)) fail(key, "expected a non-zero direction");
    return v / len;
}

void JsonReader::finish() const {
    for (auto it = m_json->begin(); it != m_json->end(); ++it) {
        if (m_read.count(it.key())) continue;
        std::string known;
        for (const auto& k : m_read) known += (known.empty() ? "" : ", ") + k;
        fail(it.key(), "unknown field \"" + it.key() + "\"" + (known.empty() ? "" : "; known fields here: " + known));
    }
}

Json parse_json_text(const std::string& text, const std::string& file) {
    try {
        return Json::parse(text, nullptr, true, /*ignore_comments=*/true);
    } catch (const Json::parse_error& e) {
        // nlohmann reports a byte offset; people need a line and a column.
        size_t line = 1, col = 1;
        for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
            if (text[i] == '\n') {
                ++line;
                col = 1;
            } else
                ++col;
        }
        std::string what = e.what();
        const auto pos = what.find("syntax error");
        throw InputError(file, "",
                         "line " + std::to_string(line) + ", column " + std::to_string(col) +
                             ": invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
    } catch (const Json::exception& e) {  // e.g. a number too large for a double
        throw InputError(file, "", std::string("invalid JSON: ") + e.what());
    }
}

}  // namespace pivol
