// `--max-memory SIZE`, shared by the subcommands that build scenes: caps what pivol allocates
// (core/memory_budget.h), so a render that would not fit is refused before it starts.
#pragma once
#include <CLI/CLI.hpp>

#include "core/memory_budget.h"

namespace pivol {

inline void add_max_memory_option(CLI::App& cmd) {
    cmd.add_option_function<std::string>(
           "--max-memory", [](const std::string& size) { set_memory_limit(*parse_byte_size(size)); },
           "Refuse (exit 2) a scene whose grids, light caches and film would take more than this, e.g. 8G, "
           "512M (default: the memory the machine has available)")
        ->check([](const std::string& size) {
            return parse_byte_size(size) ? std::string() : "\"" + size + "\" is not a size such as 8G, 512M or 1000000";
        });
}

}  // namespace pivol
