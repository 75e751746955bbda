// How pivol's command line explains itself: option descriptions that state their default,
// validators that say what a value should have been ("--spp: \"four\" is not a whole
// number"), and, for an argument no option takes, the nearest known name ("did you mean
// --spp?") or the list of those that exist.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/base/number_text.h"

namespace pivol {

// "description (default: value)": every option's help states its default.
std::string with_default(const std::string& description, const std::string& default_value);
std::string with_default(const std::string& description, double default_value);
// "a, b, c", for defaults that are lists and for the choices of an option.
std::string joined(const std::vector<std::string>& items);

// Accept only a whole number (before CLI::Range, whose message would say "not in range").
CLI::Validator whole_number();
// Accept only a finite number, or the word `alternative` where one is given ("auto").
CLI::Validator finite_number(const std::string& alternative = "");

// The options render and compare share: --width and --height (overriding the scene's film),
// and -t/--threads.
void add_film_size_options(CLI::App& command, int& width, int& height);
void add_threads_option(CLI::App& command, int& threads);
// --max-memory SIZE (8G, 512M): caps what pivol allocates (core/base/memory_budget.h), so a render
// that would not fit is refused before it starts.
void add_max_memory_option(CLI::App& command);

// Prints the error of a failed parse, with the nearest option or command for an unknown
// one, and the help to run; returns the exit code for bad input (2).
int report_parse_error(const CLI::App& app, const CLI::ParseError& error);

}  // namespace pivol
