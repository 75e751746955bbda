// The parameter list of one pbrt-v4 directive ("float radius" 10 "rgb L" [1 1 1] ...), with
// typed reads that mark what was read: as pbrt-v4's ParameterDictionary, a parameter nobody
// read is an error (finish()), so a typo or a feature pivol does not render never passes
// silently.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/base/color.h"
#include "core/base/error.h"
#include "core/base/math.h"
#include "core/scene/pbrt/pbrt_tokenizer.h"

namespace pivol {

struct PbrtParameter {
    std::string type, name;
    std::vector<double> numbers;
    std::vector<std::string> strings;  // strings, textures, named spectra; bools as "true"/"false"
    PbrtLocation where;
    bool used = false;
};

// What a colour parameter stands for, which decides how a spectrum becomes RGB (pbrt_spectra.h).
enum class SpectrumRole { emission, coefficient };

// A feature of pbrt-v4 that pivol does not render (as against a mistake in the file): an error,
// or under --lenient a warning and the directive skipped.
class PbrtUnsupported : public InputError {
public:
    using InputError::InputError;
};

class PbrtParameters {
public:
    // `directive` names the directive in messages (`Shape "sphere"`). With `lenient_warnings`,
    // a parameter nothing read is a warning added there instead of an error.
    PbrtParameters(std::vector<PbrtParameter> list, std::string directive, PbrtLocation where,
                   std::vector<std::string>* lenient_warnings = nullptr);

    bool has(const std::string& name) const;
    double one_float(const std::string& name, double fallback);
    int one_int(const std::string& name, int fallback);
    bool one_bool(const std::string& name, bool fallback);
    std::string one_string(const std::string& name, const std::string& fallback);
    std::optional<Vec3> one_point3(const std::string& name);  // point3, vector3, normal (and v3's point, ...)
    std::vector<double> floats(const std::string& name);
    std::vector<long> ints(const std::string& name);
    std::vector<Vec3> point3s(const std::string& name);
    std::vector<double> point2s(const std::string& name);  // "point2" (and "float"): two numbers each
    // The texture a parameter names ("texture reflectance" "checks"), or nothing.
    std::optional<std::string> texture(const std::string& name);
    // "rgb", "spectrum" (wavelength-value pairs, or a named spectrum) or "blackbody"; a
    // "texture" of that name is an error (pivol reads no textures yet).
    std::optional<RGB> spectrum(const std::string& name, SpectrumRole role);
    // A float, or a named glass's index ("spectrum eta" "glass-BK7").
    double index_of_refraction(const std::string& name, double fallback);
    // Marks a parameter as read although pivol does without it; returns whether it was given.
    bool ignore(const std::string& name);

    // Throws for the first parameter that nothing read.
    void finish() const;
    [[noreturn]] void fail(const std::string& name, const std::string& message) const;
    [[noreturn]] void fail_here(const std::string& message) const;
    // A feature pivol does without where it is given: under --lenient a warning, else it throws
    // PbrtUnsupported. `name` may be empty (the directive as a whole).
    void tolerate(const std::string& name, const std::string& message);
    // Throw PbrtUnsupported.
    [[noreturn]] void unsupported(const std::string& name, const std::string& message) const;
    [[noreturn]] void unsupported_here(const std::string& message) const;
    const std::string& directive() const { return m_directive; }
    const PbrtLocation& where() const { return m_where; }

private:
    PbrtParameter* find(const std::string& name, const std::vector<std::string>& types);
    const PbrtParameter* find_any(const std::string& name) const;
    const PbrtParameter& single(const std::string& name, PbrtParameter& p, size_t count) const;

    std::vector<PbrtParameter> m_list;
    std::string m_directive;
    PbrtLocation m_where;
    std::vector<std::string>* m_lenient_warnings;
};

// The "type name" value pairs that follow a directive's own arguments in `tokens`, read up to
// the next directive. Throws InputError for an unknown type, a value not of it, or a list
// without its closing bracket.
PbrtParameters read_parameter_list(PbrtTokenizer& tokens, const std::string& directive, const PbrtLocation& where,
                                   std::vector<std::string>* lenient_warnings);

}  // namespace pivol
