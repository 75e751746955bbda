// What a render built before its first sample (BVH, grids, light caches, tables), how long
// each took and how much memory it holds: printed at the end of every render, so that a scene
// visibly pays only for what it uses.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace pivol {

struct BuildRecord {
    std::string part;
    std::string detail;
    double seconds = 0.0;
    size_t bytes = 0;
};

struct BuildLog {
    std::vector<BuildRecord> records;
    void add(std::string part, std::string detail, double seconds, size_t bytes) {
        records.push_back({std::move(part), std::move(detail), seconds, bytes});
    }
};

}  // namespace pivol
