// Where grid media come from: an OpenVDB file, or procedural fBm noise baked onto a grid.
// Both produce the same DensityGrid, so every integrator sees one kind of grid medium.
#pragma once
#include <memory>
#include <string>

#include "core/base/function_ref.h"
#include "core/media/density_grid.h"

namespace pivol {

enum class BadVoxelPolicy { reject, clamp };

// Reads the active voxels and tiles of float grid `grid_name` of `path` into a sparse grid over
// their bounding box (plus a layer of zero padding); `world_from_grid` is applied after the
// file's own transform.
// Throws InputError naming `scene_file` and `pointer` for a missing file, a missing or
// non-float grid (listing the grids present), or NaN/Inf/negative voxels (with their count
// and the first coordinate) unless `policy` is clamp, which maps them to zero.
std::shared_ptr<const DensityGrid> load_vdb_density(const std::string& path, const std::string& grid_name,
                                                    const Mat4& world_from_grid, BadVoxelPolicy policy,
                                                    const std::string& scene_file, const std::string& pointer);

// The density of voxel (i, j, k) of a dense grid.
using DenseVoxelValue = FunctionRef<float(int i, int j, int k)>;

// A dense grid of n voxels filling `box` in its own space, voxel centres at
// box.lo + (i + 0.5) size / n and zero beyond them (as pbrt-v4's "uniformgrid" medium places its
// samples, and the baked noise), placed in the world by `world_from_box`. `what` names it in
// the memory check's message.
std::shared_ptr<const DensityGrid> dense_density_in_box(glm::ivec3 n, const Bounds3& box, const Mat4& world_from_box,
                                                        DenseVoxelValue value, const std::string& what);

struct NoiseParams {
    Bounds3 box{Vec3(-1.0), Vec3(1.0)};  // world box the cloud fills
    int resolution = 64;                 // voxels along each axis
    int octaves = 4;
    double frequency = 4.0;  // lattice cells across the box at the first octave
    double coverage = 0.5;   // bias of the noise: higher gives a fuller cloud
    double sharpness = 3.0;  // gain applied before clamping to [0, 1]
    uint64_t seed = 1;
};

// Smooth value-noise fBm (octaves halving in amplitude, doubling in frequency) shaped by a
// spherical falloff so the cloud is compact, clamped to [0, 1] and zero near the box faces,
// in the manner of the paper's Fig. 5 (docs/reference-scenes.md describes the recipe of
// scenes/cloud.vdb).
std::shared_ptr<const DensityGrid> bake_noise_density(const NoiseParams& params);

}  // namespace pivol
