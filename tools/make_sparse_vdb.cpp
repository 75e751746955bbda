// Writes the grid of the sparse stress scene (scenes/stress/sparse_cloud.json): a float grid
// `density` spanning SIZE^3 voxels of index space (2,000 by default) of which about 1 % are
// active, as a dozen cloud-like blobs scattered through the box.
//   make_sparse_vdb OUTPUT.vdb [SIZE]      (`make sparse-stress` runs it into build/out/)
// Such a grid held densely would take 32 GB; pivol stores only the bricks the blobs touch.
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

struct Blob {
    double x, y, z, radius;  // as fractions of SIZE
};

// Fixed positions, so every run writes the same file; the blobs fill about 1.2 % of the box, and
// the first and fifth reach its corners, so the active voxels' bounding box is the whole box.
constexpr Blob k_blobs[] = {
    {0.07, 0.07, 0.07, 0.075}, {0.70, 0.30, 0.25, 0.065}, {0.45, 0.55, 0.50, 0.085}, {0.25, 0.75, 0.65, 0.060},
    {0.93, 0.93, 0.93, 0.070}, {0.55, 0.20, 0.75, 0.055}, {0.15, 0.45, 0.80, 0.050}, {0.85, 0.50, 0.45, 0.055},
    {0.35, 0.30, 0.60, 0.045}, {0.60, 0.80, 0.30, 0.060}, {0.30, 0.60, 0.20, 0.050}, {0.80, 0.15, 0.55, 0.045},
};

// A blob's density at offset (dx, dy, dz) voxels from its centre: a falloff from 1 at the centre
// to 0 at its radius, roughened by a few sine waves so that the edge looks like a cloud.
double blob_density(double dx, double dy, double dz, double radius) {
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz) / radius;
    const double wobble = 0.15 * std::sin(dx * 0.11 + dy * 0.05) * std::cos(dz * 0.09 - dx * 0.04) +
                          0.08 * std::sin(dy * 0.23 + dz * 0.19);
    const double d = 2.0 * (1.0 - r + wobble);
    return d <= 0.0 ? 0.0 : std::min(d, 1.0);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: make_sparse_vdb OUTPUT.vdb [SIZE]\n");
        return 2;
    }
    const int size = argc == 3 ? std::atoi(argv[2]) : 2000;
    if (size < 16) {
        std::fprintf(stderr, "make_sparse_vdb: SIZE must be at least 16\n");
        return 2;
    }
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    // The box spans [0, 2]^3 m whatever SIZE is: voxel centres at (i + 0.5) * 2 / SIZE.
    const double voxel = 2.0 / size;
    auto transform = openvdb::math::Transform::createLinearTransform(voxel);
    transform->postTranslate(openvdb::Vec3d(0.5 * voxel));
    grid->setTransform(transform);
    auto accessor = grid->getAccessor();
    for (const Blob& b : k_blobs) {
        const double cx = b.x * size, cy = b.y * size, cz = b.z * size, radius = b.radius * size;
        const int reach = int(std::ceil(radius * 1.3));  // the wobble pushes the edge out by up to 23 %
        for (int z = int(cz) - reach; z <= int(cz) + reach; ++z)
            for (int y = int(cy) - reach; y <= int(cy) + reach; ++y)
                for (int x = int(cx) - reach; x <= int(cx) + reach; ++x) {
                    if (x < 0 || y < 0 || z < 0 || x >= size || y >= size || z >= size) continue;
                    const double d = blob_density(x - cx, y - cy, z - cz, radius);
                    if (d <= 0.0) continue;
                    const openvdb::Coord c(x, y, z);
                    accessor.setValue(c, std::max(accessor.getValue(c), float(d)));
                }
    }
    grid->pruneGrid();  // the blobs' cores (density 1) become tiles, as in production files
    openvdb::io::File(argv[1]).write({grid});
    const double active = double(grid->activeVoxelCount()), box = double(size) * size * size;
    std::printf("%s: %d^3 index space, %.0f active voxels (%.2f %% of the box)\n", argv[1], size, active,
                100.0 * active / box);
    return 0;
}
