// Packing units and results as bytes: a Unit header, then one record per pixel of its tiles,
// tile by tile in row order. The records are raw Film::Pixel words (with the pixel's feature sums
// for a film with feature buffers): the ranks of one job run
// one binary on machines of one byte order.
#include "apps/mpi/tile_messages.h"

#include <mpi.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <type_traits>

namespace pivol {

namespace {

// A pixel's record in a film with feature buffers.
struct PixelWithFeatures {
    Film::Pixel pixel;
    FeatureSums features;
};
static_assert(std::is_trivially_copyable_v<PixelWithFeatures> && std::is_trivially_copyable_v<Unit>);

template <typename PerPixel>
void for_each_unit_pixel(const Unit& unit, const TileGrid& grid, PerPixel&& f) {
    for (int tile = unit.first_tile; tile < unit.end_tile; ++tile)
        for (int y = grid.y0(tile); y < grid.y1(tile); ++y)
            for (int x = grid.x0(tile); x < grid.x1(tile); ++x) f(x, y);
}

size_t unit_pixels(const Unit& unit, const TileGrid& grid) {
    size_t n = 0;
    for (int tile = unit.first_tile; tile < unit.end_tile; ++tile)
        n += size_t(grid.x1(tile) - grid.x0(tile)) * (grid.y1(tile) - grid.y0(tile));
    return n;
}

// One pixel record of type T per pixel of the unit, after the header.
template <typename T, typename Record>
std::vector<std::byte> pack(const Unit& unit, const TileGrid& grid, Record&& record) {
    std::vector<std::byte> bytes(sizeof(Unit) + unit_pixels(unit, grid) * sizeof(T));
    std::memcpy(bytes.data(), &unit, sizeof(Unit));
    std::byte* out = bytes.data() + sizeof(Unit);
    for_each_unit_pixel(unit, grid, [&](int x, int y) {
        const T value = record(x, y);
        std::memcpy(out, &value, sizeof(T));
        out += sizeof(T);
    });
    return bytes;
}

template <typename T, typename Use>
Unit unpack(const std::vector<std::byte>& bytes, const TileGrid& grid, Use&& use) {
    Unit unit;
    if (bytes.size() < sizeof(Unit)) throw std::runtime_error("a distributed-render message is truncated");
    std::memcpy(&unit, bytes.data(), sizeof(Unit));
    if (unit.first_tile < 0 || unit.end_tile > grid.count() || unit.first_tile > unit.end_tile ||
        bytes.size() != sizeof(Unit) + unit_pixels(unit, grid) * sizeof(T))
        throw std::runtime_error("a distributed-render message does not fit the image's tiles");
    const std::byte* in = bytes.data() + sizeof(Unit);
    for_each_unit_pixel(unit, grid, [&](int x, int y) {
        T value;
        std::memcpy(&value, in, sizeof(T));
        in += sizeof(T);
        use(x, y, value);
    });
    return unit;
}

}  // namespace

void Messenger::send(int rank, Tag tag, const std::vector<std::byte>& bytes) {
    MPI_Send(bytes.data(), int(bytes.size()), MPI_BYTE, rank, int(tag), MPI_COMM_WORLD);
    ++messages_sent;
    bytes_sent += bytes.size();
}

std::optional<Message> Messenger::poll() {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) return std::nullopt;
    int size = 0;
    MPI_Get_count(&status, MPI_BYTE, &size);
    Message m{status.MPI_SOURCE, Tag(status.MPI_TAG), std::vector<std::byte>(size_t(size))};
    MPI_Recv(m.bytes.data(), size, MPI_BYTE, m.source, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    ++messages_received;
    bytes_received += m.bytes.size();
    return m;
}

// 0.2 ms: short beside a unit's rendering, long enough that polling costs a sleeping rank little
// of a core (both measured in BENCHMARKS.md, "MPI scaling": "What these figures say", "A model
// for 16 to 1024 ranks").
void Messenger::nap() { std::this_thread::sleep_for(std::chrono::microseconds(200)); }

std::vector<std::byte> unit_message(const Unit& unit, const TileGrid& grid, const Film& film) {
    return pack<uint32_t>(unit, grid, [&](int x, int y) { return film.taken(x, y); });
}

Unit read_unit_message(const std::vector<std::byte>& bytes, const TileGrid& grid, Film& film) {
    return unpack<uint32_t>(bytes, grid, [&](int x, int y, uint32_t next) { film.reset_pixel(x, y, next); });
}

std::vector<std::byte> result_message(const Unit& unit, const TileGrid& grid, const Film& film) {
    if (film.has_features())
        return pack<PixelWithFeatures>(unit, grid, [&](int x, int y) {
            return PixelWithFeatures{film.pixel(x, y), film.features(x, y)};
        });
    return pack<Film::Pixel>(unit, grid, [&](int x, int y) { return film.pixel(x, y); });
}

MergedResult merge_result_message(const std::vector<std::byte>& bytes, const TileGrid& grid, Film& film) {
    const Unit unit =
        film.has_features()
            ? unpack<PixelWithFeatures>(
                  bytes, grid,
                  [&](int x, int y, const PixelWithFeatures& p) { film.merge_pixel(x, y, p.pixel, &p.features); })
            : unpack<Film::Pixel>(bytes, grid, [&](int x, int y, const Film::Pixel& p) { film.merge_pixel(x, y, p); });
    bool complete = true;
    for_each_unit_pixel(unit, grid, [&](int x, int y) { complete = complete && film.taken(x, y) >= unit.target; });
    return {unit, complete};
}

std::vector<std::byte> text_bytes(const std::string& text) {
    std::vector<std::byte> bytes(text.size());
    std::memcpy(bytes.data(), text.data(), text.size());
    return bytes;
}

std::string bytes_text(const std::vector<std::byte>& bytes) {
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace pivol
