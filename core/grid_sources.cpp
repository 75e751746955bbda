// OpenVDB loading and procedural noise baking.
#include "core/grid_sources.h"

#include <openvdb/openvdb.h>

#include <filesystem>

#include "core/error.h"
#include "core/rng.h"

namespace pivol {

namespace {
Mat4 vdb_index_to_world(const openvdb::math::Transform& xf) {
    // The map is affine for the grids we accept: read it off the images of the unit vectors.
    if (!xf.isLinear()) throw std::runtime_error("non-linear VDB transforms are not supported");
    const auto o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
    Mat4 m(1.0);
    for (int a = 0; a < 3; ++a) {
        openvdb::Vec3d e(0, 0, 0);
        e[a] = 1;
        const auto w = xf.indexToWorld(e) - o;
        m[a] = glm::dvec4(w.x(), w.y(), w.z(), 0.0);
    }
    m[3] = glm::dvec4(o.x(), o.y(), o.z(), 1.0);
    return m;
}
}  // namespace

std::shared_ptr<const DensityGrid> load_vdb_density(const std::string& path, const std::string& grid_name,
                                                    const Mat4& world_from_grid, BadVoxelPolicy policy,
                                                    const std::string& scene_file, const std::string& pointer) {
    static const bool initialized = (openvdb::initialize(), true);  // once, thread-safe
    (void)initialized;
    if (!std::filesystem::is_regular_file(path))
        throw InputError(scene_file, pointer, "VDB file \"" + path + "\" does not exist or is not a file");
    openvdb::GridBase::Ptr base;
    std::string names;
    try {
        openvdb::io::File file(path);
        file.open();
        for (auto it = file.beginName(); it != file.endName(); ++it) names += (names.empty() ? "" : ", ") + it.gridName();
        if (file.hasGrid(grid_name)) base = file.readGrid(grid_name);
        file.close();
    } catch (const openvdb::Exception& e) {
        throw InputError(scene_file, pointer, "cannot read VDB file \"" + path + "\": " + e.what());
    }
    if (!base)
        throw InputError(scene_file, pointer, "VDB file \"" + path + "\" has no grid named \"" + grid_name +
                                                  "\"; grids present: " + (names.empty() ? "none" : names));
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) throw InputError(scene_file, pointer, "grid \"" + grid_name + "\" in \"" + path + "\" is not a float grid");

    const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
    if (bbox.empty()) {
        // An empty grid is a valid (invisible) medium: one zero voxel.
        return std::make_shared<DensityGrid>(glm::ivec3(2), std::vector<float>(8, 0.0f),
                                             world_from_grid * vdb_index_to_world(grid->transform()));
    }
    const openvdb::Coord lo = bbox.min() - openvdb::Coord(1), hi = bbox.max() + openvdb::Coord(1);
    const glm::ivec3 dims(hi.x() - lo.x() + 1, hi.y() - lo.y() + 1, hi.z() - lo.z() + 1);
    if (double(dims.x) * dims.y * dims.z > 2.0e9)
        throw InputError(scene_file, pointer, "grid \"" + grid_name + "\" is too large to hold densely");
    std::vector<float> values(size_t(dims.x) * dims.y * dims.z, 0.0f);
    size_t bad = 0;
    openvdb::Coord first_bad;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);  // a tile covers many voxels
        float v = *it;
        if (!std::isfinite(v) || v < 0.0f) {
            if (bad == 0) first_bad = box.min();
            bad += box.volume();
            v = 0.0f;
        }
        for (auto c = box.begin(); c; ++c) {
            const openvdb::Coord d = *c - lo;
            values[(size_t(d.z()) * dims.y + d.y()) * dims.x + d.x()] = v;
        }
    }
    if (bad > 0 && policy == BadVoxelPolicy::reject)
        throw InputError(scene_file, pointer, "grid \"" + grid_name + "\" in \"" + path + "\" has " + std::to_string(bad) +
                                                  " NaN, infinite or negative voxels, the first at (" +
                                                  std::to_string(first_bad.x()) + ", " + std::to_string(first_bad.y()) +
                                                  ", " + std::to_string(first_bad.z()) +
                                                  "); set \"bad_voxels\": \"clamp\" to treat them as zero");
    const Mat4 shift = glm::translate(Mat4(1.0), Vec3(lo.x(), lo.y(), lo.z()));
    return std::make_shared<DensityGrid>(dims, std::move(values),
                                         world_from_grid * vdb_index_to_world(grid->transform()) * shift);
}

namespace {
// Value noise: smoothstep-interpolated random values on the integer lattice, from a hash.
double lattice_value(int x, int y, int z, uint64_t seed) {
    const uint64_t packed = uint64_t(uint32_t(x)) ^ (uint64_t(uint32_t(y)) << 21) ^ (uint64_t(uint32_t(z)) << 42);
    const uint64_t h = mix64(seed ^ mix64(packed));
    return to_unit_double(h);
}
double smooth(double t) { return t * t * (3.0 - 2.0 * t); }
double value_noise(const Vec3& p, uint64_t seed) {
    const Vec3 f = glm::floor(p);
    const glm::ivec3 i(f);
    const Vec3 w(smooth(p.x - f.x), smooth(p.y - f.y), smooth(p.z - f.z));
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        const double weight = (dx ? w.x : 1 - w.x) * (dy ? w.y : 1 - w.y) * (dz ? w.z : 1 - w.z);
        sum += weight * lattice_value(i.x + dx, i.y + dy, i.z + dz, seed);
    }
    return sum;
}
}  // namespace

std::shared_ptr<const DensityGrid> bake_noise_density(const NoiseParams& p) {
    const int n = p.resolution;
    const int padded = n + 2;
    std::vector<float> values(size_t(padded) * padded * padded, 0.0f);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const Vec3 u = (Vec3(i, j, k) + 0.5) / double(n);  // in [0,1]^3
                double fbm = 0.0, amplitude = 1.0, total = 0.0, freq = p.frequency;
                for (int o = 0; o < p.octaves; ++o) {
                    fbm += amplitude * value_noise(u * freq, mix64(p.seed + uint64_t(o)));
                    total += amplitude;
                    amplitude *= 0.5;
                    freq *= 2.0;
                }
                fbm /= total;
                const Vec3 c = 2.0 * u - 1.0;
                const double base = 1.0 - glm::length(c) / 0.8;
                double d = std::clamp((base + 0.9 * (fbm - 1.0 + p.coverage)) * p.sharpness, 0.0, 1.0);
                if (max_abs_component(c) > 0.9) d = 0.0;
                values[(size_t(k + 1) * padded + (j + 1)) * padded + (i + 1)] = float(d);
            }
    // Voxel centres sit at box.lo + (i + 0.5) * size / n; padded index 0 is one voxel outside.
    const Vec3 voxel = p.box.extent() / double(n);
    Mat4 m = glm::translate(Mat4(1.0), p.box.lo + voxel * 0.5 - voxel);
    m = glm::scale(m, voxel);
    return std::make_shared<DensityGrid>(glm::ivec3(padded), std::move(values), m);
}

}  // namespace pivol
