// How every subcommand turns exceptions into exit codes and messages: bad input (InputError,
// naming the file and field) is 2, a failure while working is 1, a stop request (Ctrl-C,
// SIGTERM) honoured before any image was written 130.
#pragma once
#include <exception>
#include <iostream>
#include <string>

#include "core/base/error.h"
#include "core/base/stop_request.h"

namespace pivol {

struct ErrorReport {
    int exit_code;
    std::string message;  // the line to print, "pivol: error: ..."
};

// The report of the exception being handled: call it inside a catch block. Exceptions that
// are not std::exceptions propagate, as they would without it.
inline ErrorReport current_error_report(const char* what) {
    try {
        throw;
    } catch (const InputError& e) {
        return {2, std::string("pivol: error: ") + e.what()};
    } catch (const StopRequested&) {
        return {130, std::string("pivol: ") + what + " interrupted before its first image; nothing was written"};
    } catch (const std::exception& e) {
        return {1, std::string("pivol: ") + what + " failed: " + e.what()};
    }
}

template <typename Body>
int run_reporting_errors(const char* what, const Body& body) {
    try {
        return body();
    } catch (...) {
        const ErrorReport report = current_error_report(what);
        std::cerr << report.message << "\n";
        return report.exit_code;
    }
}

}  // namespace pivol
