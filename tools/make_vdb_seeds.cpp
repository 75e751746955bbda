// Writes small, valid VDB files in every variant pivol's loader may meet, as the seed corpus
// of the VDB fuzzer (make fuzz):  make_vdb_seeds OUT_FOLDER
// Variants: grid classes (fog volume, level set, unknown), compression (none, zip, active mask,
// blosc where OpenVDB has it), half-float storage, linear transforms (uniform scale, scale and
// translation, non-uniform scale, rotation), file and grid metadata of every fixed-size type,
// several grids in one file, an instanced grid, a vector grid beside the float one, tiles.
#include <openvdb/io/Compression.h>
#include <openvdb/openvdb.h>

#include <cstdio>
#include <string>

namespace {

using openvdb::FloatGrid;

FloatGrid::Ptr small_ball(const std::string& name, int n, openvdb::math::Transform::Ptr transform) {
    auto grid = FloatGrid::create(0.0f);
    grid->setName(name);
    grid->setTransform(transform);
    auto a = grid->getAccessor();
    for (int x = -n; x < n; ++x)
        for (int y = -n; y < n; ++y)
            for (int z = -n; z < n; ++z) {
                const float d = float(x * x + y * y + z * z) / float(n * n);
                if (d < 1.0f) a.setValue(openvdb::Coord(x, y, z), 1.0f - d);
            }
    return grid;
}

void write(const std::string& folder, const std::string& name, const openvdb::GridPtrVec& grids,
           uint32_t compression = openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK,
           const openvdb::MetaMap& file_metadata = {}) {
    openvdb::io::File file(folder + "/" + name + ".vdb");
    file.setCompression(compression);
    file.write(grids, file_metadata);
    std::printf("%s/%s.vdb\n", folder.c_str(), name.c_str());
}

openvdb::math::Transform::Ptr scale(double s) { return openvdb::math::Transform::createLinearTransform(s); }

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_vdb_seeds OUT_FOLDER\n");
        return 2;
    }
    openvdb::initialize();
    const std::string out = argv[1];
    write(out, "uncompressed", {small_ball("density", 4, scale(0.25))}, openvdb::io::COMPRESS_NONE);
    write(out, "zip", {small_ball("density", 4, scale(0.25))}, openvdb::io::COMPRESS_ZIP);
    write(out, "active_mask", {small_ball("density", 4, scale(0.25))}, openvdb::io::COMPRESS_ACTIVE_MASK);
#ifdef OPENVDB_USE_BLOSC
    write(out, "blosc", {small_ball("density", 4, scale(0.25))}, openvdb::io::COMPRESS_BLOSC);
#endif

    auto half = small_ball("density", 4, scale(0.25));
    half->setSaveFloatAsHalf(true);
    write(out, "half_float", {half});

    auto level_set = small_ball("density", 4, scale(0.1));
    level_set->setGridClass(openvdb::GRID_LEVEL_SET);
    write(out, "level_set_class", {level_set});
    auto fog = small_ball("density", 4, scale(0.1));
    fog->setGridClass(openvdb::GRID_FOG_VOLUME);
    write(out, "fog_volume_class", {fog});

    auto translated = openvdb::math::Transform::createLinearTransform(0.5);
    translated->postTranslate(openvdb::Vec3d(1.0, -2.0, 0.5));
    write(out, "scale_translate", {small_ball("density", 3, translated)});
    auto nonuniform = openvdb::math::Transform::createLinearTransform(0.5);
    nonuniform->postScale(openvdb::Vec3d(1.0, 2.0, 0.5));
    write(out, "nonuniform_scale", {small_ball("density", 3, nonuniform)});
    auto rotated = openvdb::math::Transform::createLinearTransform(0.5);
    rotated->postRotate(0.7, openvdb::math::Y_AXIS);
    write(out, "rotated", {small_ball("density", 3, rotated)});

    auto tiled = FloatGrid::create(0.0f);
    tiled->setName("density");
    tiled->fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(15)), 0.5f, /*active=*/true);
    write(out, "tiles", {tiled});

    auto with_metadata = small_ball("density", 3, scale(0.25));
    with_metadata->insertMeta("a_bool", openvdb::BoolMetadata(true));
    with_metadata->insertMeta("an_int64", openvdb::Int64Metadata(-7));
    with_metadata->insertMeta("a_double", openvdb::DoubleMetadata(2.5));
    with_metadata->insertMeta("a_vec3d", openvdb::Vec3DMetadata(openvdb::Vec3d(1, 2, 3)));
    with_metadata->insertMeta("a_mat4d", openvdb::Mat4DMetadata(openvdb::Mat4d::identity()));
    with_metadata->insertMeta("a_string", openvdb::StringMetadata("cloud"));
    openvdb::MetaMap file_metadata;
    file_metadata.insertMeta("creator", openvdb::StringMetadata("make_vdb_seeds"));
    file_metadata.insertMeta("frame", openvdb::Int32Metadata(12));
    write(out, "metadata", {with_metadata}, openvdb::io::COMPRESS_ZIP, file_metadata);

    auto first = small_ball("density", 3, scale(0.25));
    auto instance = first->copyGrid();  // shares the tree: written as an instance
    instance->setName("instance");
    auto velocity = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    velocity->setName("velocity");
    velocity->getAccessor().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1.0f, 0.0f, 0.0f));
    write(out, "several_grids", {velocity, first, instance});
    return 0;
}
