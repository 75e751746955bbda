// Typed, checked reads of a pbrt-v4 directive's parameters.
#include "core/scene/pbrt/pbrt_parameters.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "core/base/error.h"
#include "core/base/number_text.h"
#include "core/scene/pbrt/pbrt_spectra.h"

namespace pivol {

namespace {

const std::vector<std::string> k_point3_types = {"point3", "vector3", "normal3", "normal", "point", "vector"};
const std::vector<std::string> k_spectrum_types = {"rgb", "color", "spectrum", "blackbody"};

std::string joined(const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
    return text;
}

// pbrt-v4's named illuminants that pivol knows (others are metals' and cameras' curves).
std::optional<TabulatedSpectrum> named_illuminant(const std::string& name) {
    if (name == "stdillum-E") return TabulatedSpectrum{{360.0, 1.0}, {830.0, 1.0}};
    if (name == "stdillum-A") return blackbody_spectrum(2856.0);  // CIE A: Planck at 2856 K
    return std::nullopt;
}

const std::vector<std::string>& parameter_types() {
    static const std::vector<std::string> k_types = {"integer", "float",  "point2", "vector2",  "point3",   "vector3",
                                                     "normal3", "normal", "point",  "vector",   "bool",     "string",
                                                     "texture", "rgb",    "color",  "spectrum", "blackbody"};
    return k_types;
}

void read_values(PbrtTokenizer& tokens, PbrtParameter& p, const std::string& directive) {
    auto value = [&](const PbrtToken& t) {
        if (t.kind == PbrtToken::Kind::number)
            p.numbers.push_back(pbrt_number(t, directive));
        else if (t.kind == PbrtToken::Kind::string ||
                 (t.kind == PbrtToken::Kind::word && (t.text == "true" || t.text == "false")))
            p.strings.push_back(t.text);
        else
            throw InputError(t.where.file, "",
                             t.where.text() + ": " + directive + ": \"" + t.text + "\" is not a value of \"" + p.type +
                                 " " + p.name + "\"");
    };
    const std::optional<PbrtToken> first = tokens.next();
    if (!first)
        throw InputError(p.where.file, "",
                         p.where.text() + ": " + directive + ": \"" + p.type + " " + p.name +
                             "\" has no value before the end of the file");
    if (first->kind != PbrtToken::Kind::open_bracket) {
        value(*first);
    } else {
        while (true) {
            const std::optional<PbrtToken> t = tokens.next();
            if (!t)
                throw InputError(
                    p.where.file, "",
                    p.where.text() + ": " + directive + ": the values of \"" + p.name + "\" have no closing ]");
            if (t->kind == PbrtToken::Kind::close_bracket) break;
            value(*t);
        }
    }
    const bool numeric = p.type != "bool" && p.type != "string" && p.type != "texture" && p.type != "spectrum";
    if ((numeric && !p.strings.empty()) || (!numeric && p.type != "spectrum" && !p.numbers.empty()) ||
        (!p.numbers.empty() && !p.strings.empty()))
        throw InputError(p.where.file, "",
                         p.where.text() + ": " + directive + ": the values of \"" + p.type + " " + p.name +
                             "\" are not all of its type");
}

}  // namespace

PbrtParameters read_parameter_list(PbrtTokenizer& tokens, const std::string& directive, const PbrtLocation& where,
                                   std::vector<std::string>* lenient_warnings) {
    std::vector<PbrtParameter> list;
    while (tokens.peek() && tokens.peek()->kind == PbrtToken::Kind::string) {
        const PbrtToken declaration = *tokens.next();
        PbrtParameter p;
        p.where = declaration.where;
        std::istringstream words(declaration.text);
        std::string extra;
        words >> p.type >> p.name >> extra;
        if (p.name.empty() || !extra.empty())
            throw InputError(where.file, "",
                             p.where.text() + ": " + directive + ": expected a parameter \"type name\", got \"" +
                                 declaration.text + "\"");
        const auto& types = parameter_types();
        if (std::find(types.begin(), types.end(), p.type) == types.end())
            throw InputError(where.file, "",
                             p.where.text() + ": " + directive + ": unknown parameter type \"" + p.type + "\"");
        read_values(tokens, p, directive);
        list.push_back(std::move(p));
    }
    return PbrtParameters(std::move(list), directive, where, lenient_warnings);
}

PbrtParameters::PbrtParameters(std::vector<PbrtParameter> list, std::string directive, PbrtLocation where,
                               std::vector<std::string>* lenient_warnings)
    : m_list(std::move(list)),
      m_directive(std::move(directive)),
      m_where(std::move(where)),
      m_lenient_warnings(lenient_warnings) {
    for (size_t i = 0; i < m_list.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (m_list[i].name == m_list[j].name)
                throw InputError(m_where.file, "",
                                 m_list[i].where.text() + ": " + m_directive + ": parameter \"" + m_list[i].name +
                                     "\" is given twice (also at " + m_list[j].where.text() + ")");
}

bool PbrtParameters::has(const std::string& name) const { return find_any(name) != nullptr; }

const PbrtParameter* PbrtParameters::find_any(const std::string& name) const {
    for (const PbrtParameter& p : m_list)
        if (p.name == name) return &p;
    return nullptr;
}

PbrtParameter* PbrtParameters::find(const std::string& name, const std::vector<std::string>& types) {
    for (PbrtParameter& p : m_list)
        if (p.name == name && std::find(types.begin(), types.end(), p.type) != types.end()) {
            p.used = true;
            return &p;
        }
    return nullptr;
}

const PbrtParameter& PbrtParameters::single(const std::string& name, PbrtParameter& p, size_t count) const {
    const size_t given = p.numbers.size() + p.strings.size();
    if (given != count)
        fail(name, "expected " + std::to_string(count) + " value" + (count == 1 ? "" : "s") + ", got " +
                       std::to_string(given));
    return p;
}

double PbrtParameters::one_float(const std::string& name, double fallback) {
    PbrtParameter* p = find(name, {"float"});
    return p ? single(name, *p, 1).numbers.at(0) : fallback;
}

int PbrtParameters::one_int(const std::string& name, int fallback) {
    PbrtParameter* p = find(name, {"integer"});
    if (!p) return fallback;
    const double v = single(name, *p, 1).numbers.at(0);
    if (v != std::floor(v) || std::abs(v) > 2147483647.0) fail(name, number_text(v) + " is not an integer");
    return int(v);
}

bool PbrtParameters::one_bool(const std::string& name, bool fallback) {
    PbrtParameter* p = find(name, {"bool"});
    if (!p) return fallback;
    const std::string& v = single(name, *p, 1).strings.at(0);
    if (v != "true" && v != "false") fail(name, "expected true or false, got \"" + v + "\"");
    return v == "true";
}

std::string PbrtParameters::one_string(const std::string& name, const std::string& fallback) {
    PbrtParameter* p = find(name, {"string", "texture"});
    return p ? single(name, *p, 1).strings.at(0) : fallback;
}

std::optional<Vec3> PbrtParameters::one_point3(const std::string& name) {
    PbrtParameter* p = find(name, k_point3_types);
    if (!p) return std::nullopt;
    const std::vector<double>& v = single(name, *p, 3).numbers;
    return Vec3(v[0], v[1], v[2]);
}

std::vector<double> PbrtParameters::floats(const std::string& name) {
    PbrtParameter* p = find(name, {"float"});
    if (p && !p->strings.empty()) fail(name, "expected numbers");
    return p ? p->numbers : std::vector<double>{};
}

std::vector<long> PbrtParameters::ints(const std::string& name) {
    PbrtParameter* p = find(name, {"integer"});
    std::vector<long> values;
    if (!p) return values;
    if (!p->strings.empty()) fail(name, "expected integers");
    for (double v : p->numbers) {
        if (v != std::floor(v) || std::abs(v) > 2147483647.0) fail(name, number_text(v) + " is not an integer");
        values.push_back(long(v));
    }
    return values;
}

std::vector<Vec3> PbrtParameters::point3s(const std::string& name) {
    PbrtParameter* p = find(name, k_point3_types);
    std::vector<Vec3> points;
    if (!p) return points;
    if (!p->strings.empty() || p->numbers.size() % 3 != 0)
        fail(name, "expected numbers, three per point, got " + std::to_string(p->numbers.size()));
    for (size_t i = 0; i < p->numbers.size(); i += 3)
        points.emplace_back(p->numbers[i], p->numbers[i + 1], p->numbers[i + 2]);
    return points;
}

std::vector<double> PbrtParameters::point2s(const std::string& name) {
    PbrtParameter* p = find(name, {"point2", "float"});
    if (!p) return {};
    if (!p->strings.empty() || p->numbers.size() % 2 != 0)
        fail(name, "expected numbers, two per point, got " + std::to_string(p->numbers.size()));
    return p->numbers;
}

std::optional<std::string> PbrtParameters::texture(const std::string& name) {
    PbrtParameter* p = find(name, {"texture"});
    if (!p) return std::nullopt;
    return single(name, *p, 1).strings.at(0);
}

std::optional<RGB> PbrtParameters::spectrum(const std::string& name, SpectrumRole role) {
    if (const PbrtParameter* t = find(name, {"texture"})) {
        tolerate(name, "is the texture \"" + (t->strings.empty() ? std::string() : t->strings[0]) +
                           "\"; pivol reads no textures yet: give an rgb or spectrum value");
        return std::nullopt;
    }
    PbrtParameter* p = find(name, k_spectrum_types);
    if (!p) return std::nullopt;
    if (p->type == "rgb" || p->type == "color") {
        const std::vector<double>& v = single(name, *p, 3).numbers;
        if (!(std::min({v[0], v[1], v[2]}) >= 0.0)) fail(name, "the rgb values must not be negative");
        return RGB(v[0], v[1], v[2]);
    }
    TabulatedSpectrum s;
    if (p->type == "blackbody") {
        const double kelvin = single(name, *p, 1).numbers.at(0);
        if (!(kelvin > 0.0)) fail(name, "the blackbody's temperature must be positive (kelvin)");
        s = blackbody_spectrum(kelvin);
    } else if (!p->strings.empty()) {
        const std::string& spectrum_name = single(name, *p, 1).strings.at(0);
        if (spectrum_name == "stdillum-D65" && role == SpectrumRole::emission) return RGB(1.0);  // sRGB's white
        const std::optional<TabulatedSpectrum> known = named_illuminant(spectrum_name);
        if (!known)
            unsupported(name,
                        "the named spectrum \"" + spectrum_name +
                            "\" is not one pivol knows (stdillum-D65 for lights, stdillum-A, stdillum-E; a spectrum "
                            "file is not read: give its wavelength-value pairs)");
        s = *known;
    } else {
        if (p->numbers.size() < 4 || p->numbers.size() % 2 != 0)
            fail(name, "expected wavelength-value pairs (nm, value), at least two");
        for (size_t i = 0; i < p->numbers.size(); i += 2) {
            if (i > 0 && !(p->numbers[i] > p->numbers[i - 2]))
                fail(name, "the wavelengths must increase (" + number_text(p->numbers[i]) + " follows " +
                               number_text(p->numbers[i - 2]) + ")");
            if (!(p->numbers[i + 1] >= 0.0)) fail(name, "the spectrum's values must not be negative");
            s.emplace_back(p->numbers[i], p->numbers[i + 1]);
        }
    }
    const RGB rgb = role == SpectrumRole::emission ? emission_rgb(s) : coefficient_rgb(s);
    return RGB(std::max(rgb[0], 0.0), std::max(rgb[1], 0.0), std::max(rgb[2], 0.0));
}

double PbrtParameters::index_of_refraction(const std::string& name, double fallback) {
    if (PbrtParameter* p = find(name, {"spectrum"})) {
        if (p->strings.empty())
            unsupported(name,
                        "pivol renders one index of refraction for all wavelengths: give a float or a named glass");
        const std::string& glass = single(name, *p, 1).strings.at(0);
        if (const std::optional<double> ior = named_glass_ior(glass)) return *ior;
        unsupported(name, "the named spectrum \"" + glass + "\" is not a glass pivol knows (" +
                              joined(named_glass_names()) + "); give a float");
    }
    return one_float(name, fallback);
}

bool PbrtParameters::ignore(const std::string& name) {
    for (PbrtParameter& p : m_list)
        if (p.name == name) {
            p.used = true;
            return true;
        }
    return false;
}

void PbrtParameters::finish() const {
    for (const PbrtParameter& p : m_list) {
        if (p.used) continue;
        const std::string what = p.where.text() + ": " + m_directive + ": parameter \"" + p.type + " " + p.name + "\"";
        if (m_lenient_warnings) {
            m_lenient_warnings->push_back(m_where.file + ": " + what + " ignored (--lenient)");
            continue;
        }
        throw InputError(m_where.file, "",
                         what +
                             " is not one pivol reads here (misspelt, of another type, or a feature of pbrt-v4 "
                             "that pivol does not render; --lenient ignores it)");
    }
}

void PbrtParameters::fail(const std::string& name, const std::string& message) const {
    const PbrtParameter* p = find_any(name);
    const PbrtLocation& at = p ? p->where : m_where;
    throw InputError(
        m_where.file, "",
        at.text() + ": " + m_directive + ": \"" + (p ? p->type + " " : std::string()) + name + "\" " + message);
}

void PbrtParameters::fail_here(const std::string& message) const {
    throw InputError(m_where.file, "", m_where.text() + ": " + m_directive + ": " + message);
}

void PbrtParameters::unsupported(const std::string& name, const std::string& message) const {
    try {
        fail(name, message);
    } catch (const InputError& e) {
        throw PbrtUnsupported(e.file(), "", e.message());
    }
}

void PbrtParameters::tolerate(const std::string& name, const std::string& message) {
    if (!m_lenient_warnings) {
        if (name.empty()) unsupported_here(message + " (--lenient ignores it)");
        unsupported(name, message + " (--lenient ignores it)");
    }
    ignore(name);
    const PbrtParameter* p = find_any(name);
    m_lenient_warnings->push_back(m_where.file + ": " + (p ? p->where : m_where).text() + ": " + m_directive + ": " +
                                  (p ? "\"" + p->type + " " + name + "\" " : std::string()) + message +
                                  "; ignored (--lenient)");
}

void PbrtParameters::unsupported_here(const std::string& message) const {
    throw PbrtUnsupported(m_where.file, "", m_where.text() + ": " + m_directive + ": " + message);
}

}  // namespace pivol
