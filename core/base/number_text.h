// A number as people read it in messages and headers: printf's %g (1e+15, 0.25, 173.2).
#pragma once
#include <cstdio>
#include <string>

namespace pivol {

inline std::string number_text(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", value);
    return buf;
}

}  // namespace pivol
