// Error types. Bad input (scene files, meshes, grids, arguments) is an InputError and makes the
// application exit with code 2; anything else that fails at run time exits with code 1.
#pragma once
#include <stdexcept>
#include <string>

namespace pivol {

// Names the file, the JSON pointer of the offending value (may be empty) and the problem.
class InputError : public std::runtime_error {
public:
    InputError(std::string file, std::string pointer, const std::string& message)
        : std::runtime_error(format(file, pointer, message)),
          m_file(std::move(file)),
          m_pointer(std::move(pointer)),
          m_message(message) {}
    const std::string& file() const { return m_file; }
    const std::string& pointer() const { return m_pointer; }
    const std::string& message() const { return m_message; }

private:
    static std::string format(const std::string& file, const std::string& pointer, const std::string& message) {
        std::string s = file.empty() ? std::string() : file + ": ";
        if (!pointer.empty()) s += pointer + ": ";
        return s + message;
    }
    std::string m_file, m_pointer, m_message;
};

}  // namespace pivol
