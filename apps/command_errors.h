// How every subcommand turns exceptions into exit codes and messages: bad input (InputError,
// naming the file and field) is 2, a failure while working is 1.
#pragma once
#include <exception>
#include <iostream>

#include "core/base/error.h"

namespace pivol {

template <typename Body>
int run_reporting_errors(const char* what, const Body& body) {
    try {
        return body();
    } catch (const InputError& e) {
        std::cerr << "pivol: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pivol: " << what << " failed: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace pivol
