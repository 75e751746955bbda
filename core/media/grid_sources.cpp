// OpenVDB loading and procedural noise baking.
#include "core/media/grid_sources.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "core/base/deadline.h"
#include "core/base/error.h"
#include "core/base/input_file.h"
#include "core/base/memory_budget.h"
#include "core/base/rng.h"
#include "core/media/vdb_file_check.h"

namespace pivol {

namespace {
// Reading a grid runs at hundreds of MB/s; these bounds are far beyond any healthy read.
constexpr double k_vdb_read_seconds = 60.0, k_vdb_read_bytes_per_second = 10e6;

// The map is affine for the grids we accept: read it off the images of the unit vectors.
// Returns false for a transform that is not linear, not finite or singular.
bool vdb_index_to_world(const openvdb::math::Transform& xf, Mat4& m) {
    if (!xf.isLinear()) return false;
    const auto o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
    m = Mat4(1.0);
    for (int a = 0; a < 3; ++a) {
        openvdb::Vec3d e(0, 0, 0);
        e[a] = 1;
        const auto w = xf.indexToWorld(e) - o;
        m[a] = glm::dvec4(w.x(), w.y(), w.z(), 0.0);
    }
    m[3] = glm::dvec4(o.x(), o.y(), o.z(), 1.0);
    // The determinant does not see the translation, which is checked on its own.
    const double det = glm::determinant(glm::dmat3(m));
    return std::isfinite(det) && det != 0.0 && is_finite(Vec3(m[3]));
}

// The float grid `grid_name` of a file whose framing check_vdb_file_structure accepted.
openvdb::FloatGrid::Ptr read_float_grid(const std::string& path, const std::string& grid_name,
                                        const std::string& scene_file, const std::string& pointer) {
    openvdb::GridBase::Ptr base;
    bool is_other_type = false;
    std::string names;
    {
        // OpenVDB trusts the data inside a grid, which pivol does not check: bound the read.
        const double seconds =
            k_vdb_read_seconds + double(std::filesystem::file_size(path)) / k_vdb_read_bytes_per_second;
        const Deadline deadline(seconds, scene_file + ": " + pointer + ": reading VDB file \"" + path +
                                             "\" did not finish in " + std::to_string(int(seconds)) +
                                             " s; the file is damaged");
        try {
            openvdb::io::File file(path);
            // No delayed loading: a memory-mapped file that changes or shrinks while it is read
            // kills the process (SIGBUS), and every grid is read whole at once anyway.
            file.open(/*delayLoad=*/false);
            for (auto it = file.beginName(); it != file.endName(); ++it)
                names += (names.empty() ? "" : ", ") + it.gridName();
            // Only float trees are checked node by node (vdb_tree_check.h) and only they are
            // rendered: another type's tree is not read at all.
            if (file.hasGrid(grid_name)) {
                if (file.readGridMetadata(grid_name)->isType<openvdb::FloatGrid>())
                    base = file.readGrid(grid_name);
                else
                    is_other_type = true;
            }
            file.close();
        } catch (const std::bad_alloc&) {  // a buffer size read from damaged data
            throw InputError(
                scene_file, pointer,
                "cannot read VDB file \"" + path + "\": it asks for more memory than there is (a damaged buffer size)");
        } catch (const std::exception& e) {  // openvdb::Exception
            throw InputError(scene_file, pointer, "cannot read VDB file \"" + path + "\": " + e.what());
        }
    }
    if (!base && !is_other_type)
        throw InputError(scene_file, pointer,
                         "VDB file \"" + path + "\" has no grid named \"" + grid_name +
                             "\"; grids present: " + (names.empty() ? "none" : names));
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid)
        throw InputError(scene_file, pointer, "grid \"" + grid_name + "\" in \"" + path + "\" is not a float grid");
    return grid;
}
}  // namespace

std::shared_ptr<const DensityGrid> load_vdb_density(const std::string& path, const std::string& grid_name,
                                                    const Mat4& world_from_grid, BadVoxelPolicy policy,
                                                    const std::string& scene_file, const std::string& pointer) {
    static const bool initialized = (openvdb::initialize(), true);  // once, thread-safe
    (void)initialized;
    if (const auto problem = input_file_problem(path))
        throw InputError(scene_file, pointer, "VDB file \"" + path + "\" " + *problem);
    try {
        check_vdb_file_structure(path);
    } catch (const std::exception& e) {
        throw InputError(scene_file, pointer, "VDB file \"" + path + "\" is damaged or unsupported: " + e.what());
    }
    const openvdb::FloatGrid::Ptr grid = read_float_grid(path, grid_name, scene_file, pointer);
    Mat4 index_to_world;
    if (!vdb_index_to_world(grid->transform(), index_to_world))
        throw InputError(scene_file, pointer,
                         "grid \"" + grid_name + "\" in \"" + path +
                             "\" has a transform that is not linear, not finite or singular");
    index_to_world = world_from_grid * index_to_world;

    const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
    if (bbox.empty()) {
        // An empty grid is a valid (invisible) medium: one zero voxel.
        return std::make_shared<DensityGrid>(glm::ivec3(2), std::vector<float>(8, 0.0f), index_to_world);
    }
    const openvdb::Coord lo = bbox.min() - openvdb::Coord(1), hi = bbox.max() + openvdb::Coord(1);
    // In 64 bits: a damaged grid's bounds may span all of int32.
    const int64_t extent[3] = {int64_t(hi.x()) - lo.x() + 1, int64_t(hi.y()) - lo.y() + 1,
                               int64_t(hi.z()) - lo.z() + 1};
    if (*std::max_element(extent, extent + 3) > std::numeric_limits<int32_t>::max() / 2)
        throw InputError(scene_file, pointer,
                         "grid \"" + grid_name + "\" in \"" + path + "\" has active voxels " +
                             "spanning more than 2^30 voxels along an axis");
    const glm::ivec3 dims(extent[0], extent[1], extent[2]);
    // Active values only: an inactive voxel is background in a fog volume, and the background
    // outside the active voxels' box is taken as zero (docs/sparse-grids.md).
    size_t bad = 0;
    openvdb::Coord first_bad;
    const auto active_voxels = [&](VoxelVisitor visit) {
        bad = 0;
        for (auto it = grid->cbeginValueOn(); it; ++it) {
            float v = *it;
            openvdb::CoordBBox box;
            it.getBoundingBox(box);  // a tile covers many voxels
            if (!std::isfinite(v) || v < 0.0f) {
                if (bad == 0) first_bad = box.min();
                bad += box.volume();
                v = 0.0f;
            }
            const openvdb::Coord a = box.min() - lo, b = box.max() - lo;
            visit({a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, v);
        }
    };
    const Mat4 shift = glm::translate(Mat4(1.0), Vec3(lo.x(), lo.y(), lo.z()));
    auto density = std::make_shared<DensityGrid>(
        dims, index_to_world * shift, active_voxels,
        scene_file + ": " + pointer + ": grid \"" + grid_name + "\" in \"" + path + "\" (" + std::to_string(dims.x) +
            " x " + std::to_string(dims.y) + " x " + std::to_string(dims.z) + " voxels over its active bounding box)");
    if (bad > 0 && policy == BadVoxelPolicy::reject)
        throw InputError(scene_file, pointer,
                         "grid \"" + grid_name + "\" in \"" + path + "\" has " + std::to_string(bad) +
                             " NaN, infinite or negative voxels, the first at (" + std::to_string(first_bad.x()) +
                             ", " + std::to_string(first_bad.y()) + ", " + std::to_string(first_bad.z()) +
                             "); set \"bad_voxels\": \"clamp\" to treat them as zero");
    return density;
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

std::shared_ptr<const DensityGrid> dense_density_in_box(glm::ivec3 n, const Bounds3& box, const Mat4& world_from_box,
                                                        DenseVoxelValue value, const std::string& what) {
    const glm::ivec3 padded = n + 2;
    // Filled densely, then stored in bricks like any grid.
    check_memory(what + " (" + std::to_string(padded.x) + " x " + std::to_string(padded.y) + " x " +
                     std::to_string(padded.z) + " voxels)",
                 uint64_t(padded.x) * uint64_t(padded.y) * uint64_t(padded.z) * sizeof(float));
    std::vector<float> values(size_t(padded.x) * padded.y * padded.z, 0.0f);
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i)
                values[(size_t(k + 1) * padded.y + (j + 1)) * padded.x + (i + 1)] = value(i, j, k);
    // Voxel centres sit at box.lo + (i + 0.5) * size / n; padded index 0 is one voxel outside.
    const Vec3 voxel = box.extent() / Vec3(n);
    Mat4 m = glm::translate(world_from_box, box.lo + voxel * 0.5 - voxel);
    m = glm::scale(m, voxel);
    return std::make_shared<DensityGrid>(padded, values, m);
}

std::shared_ptr<const DensityGrid> bake_noise_density(const NoiseParams& p) {
    const int n = p.resolution;
    return dense_density_in_box(
        glm::ivec3(n), p.box, Mat4(1.0),
        [&](int i, int j, int k) {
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
            const double d = std::clamp((base + 0.9 * (fbm - 1.0 + p.coverage)) * p.sharpness, 0.0, 1.0);
            return max_abs_component(c) > 0.9 ? 0.0f : float(d);
        },
        "the baked noise grid");
}

}  // namespace pivol
