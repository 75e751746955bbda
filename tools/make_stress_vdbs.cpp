// Writes the VDB grids of scenes/stress/grids/ (run once; the files are committed):
//   make_stress_vdbs scenes/stress/grids
// Each is a hard case for the grid loader and the integrators: no active voxel, one active
// voxel, densities up to 1e4, NaN/Inf/negative voxels (which pivol rejects, or clamps), and two
// voxels 2,000 apart, whose dense copy would take 32 GB (pivol's sparse grid needs 60 MiB for
// its brick index, and is refused before allocating it under a smaller --max-memory).
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

namespace {

using Fill = std::function<void(openvdb::FloatGrid::Accessor&)>;

void write_grid(const std::string& path, double voxel_size, const Fill& fill) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size));
    auto accessor = grid->getAccessor();
    fill(accessor);
    openvdb::io::File(path).write({grid});
    std::printf("%s: %llu active voxels\n", path.c_str(), (unsigned long long)grid->activeVoxelCount());
}

// A ball of `n` voxels across centred on the origin, density falling from `peak` at the centre.
Fill ball(int n, float peak) {
    return [=](openvdb::FloatGrid::Accessor& a) {
        const double r = 0.5 * n;
        for (int x = -n / 2; x < n / 2; ++x)
            for (int y = -n / 2; y < n / 2; ++y)
                for (int z = -n / 2; z < n / 2; ++z) {
                    const double d =
                        std::sqrt((x + 0.5) * (x + 0.5) + (y + 0.5) * (y + 0.5) + (z + 0.5) * (z + 0.5)) / r;
                    if (d < 1.0) a.setValue(openvdb::Coord(x, y, z), float(peak * (1.0 - d * d)));
                }
    };
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_stress_vdbs OUTPUT_FOLDER\n");
        return 2;
    }
    openvdb::initialize();
    const std::string dir = argv[1];
    write_grid(dir + "/empty.vdb", 0.1, [](openvdb::FloatGrid::Accessor&) {});
    write_grid(dir + "/single_voxel.vdb", 0.5,
               [](openvdb::FloatGrid::Accessor& a) { a.setValue(openvdb::Coord(0), 1.0f); });
    write_grid(dir + "/density_1e4.vdb", 1.0 / 8.0, ball(16, 1e4f));
    write_grid(dir + "/bad_voxels.vdb", 1.0 / 8.0, [](openvdb::FloatGrid::Accessor& a) {
        ball(16, 1.0f)(a);
        a.setValue(openvdb::Coord(1, 2, 3), std::numeric_limits<float>::quiet_NaN());
        a.setValue(openvdb::Coord(-2, 0, 1), std::numeric_limits<float>::infinity());
        a.setValue(openvdb::Coord(0, -3, 0), -0.5f);
    });
    write_grid(dir + "/far_apart.vdb", 0.01, [](openvdb::FloatGrid::Accessor& a) {
        a.setValue(openvdb::Coord(0), 1.0f);
        a.setValue(openvdb::Coord(1999), 1.0f);
    });
    return 0;
}
