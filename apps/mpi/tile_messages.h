// The messages of a distributed render between rank 0 and each other rank, and their count.
// Rank 0 hands out units (a run of tiles of one pass, with each pixel's next sample index as
// its film holds it); a rank renders them and sends back its pixels' whole state
// (Film::Pixel: the sums with their exact rounding errors, count and next sample index), which
// rank 0 merges into its film exactly (Film::merge_pixel), so the image is the one a single
// process renders, bit for bit, whatever rank rendered which tile.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/image/film.h"
#include "core/render/render_loop.h"

namespace pivol {

enum class Tag : int {
    unit = 1,  // rank 0 -> rank: render this
    result,    // rank -> 0: the unit's pixels
    stop,      // rank 0 -> rank: interrupted; send what you have
    done,      // rank 0 -> rank: the render is over
    error,     // rank -> 0: rendering failed, with the message
};

// The tiles [first_tile, end_tile) of one pass, every pixel to `target` samples.
struct Unit {
    int32_t first_tile = 0, end_tile = 0;
    uint32_t target = 0;
    int tiles() const { return end_tile - first_tile; }
};

struct Message {
    int source = 0;
    Tag tag = Tag::done;
    std::vector<std::byte> bytes;
};

// Point-to-point messages, counted (rank 0's counts are the render's: every unit passes it).
class Messenger {
public:
    void send(int rank, Tag tag, const std::vector<std::byte>& bytes = {});
    // A message that has arrived, if any. It never waits: MPICH's blocking receive spins, which
    // would take a core from the render threads; callers nap() between polls instead.
    std::optional<Message> poll();
    static void nap();

    uint64_t messages_sent = 0, messages_received = 0, bytes_sent = 0, bytes_received = 0;
};

std::vector<std::byte> unit_message(const Unit& unit, const TileGrid& grid, const Film& film);
// Reads a unit message into `film`: its pixels empty, each at the next sample index it carries.
Unit read_unit_message(const std::vector<std::byte>& bytes, const TileGrid& grid, Film& film);

std::vector<std::byte> result_message(const Unit& unit, const TileGrid& grid, const Film& film);
struct MergedResult {
    Unit unit;
    bool complete;  // every pixel reached the target (false: that rank was interrupted)
};
// Adds a result's pixels to `film` (Film::merge_pixel). Throws std::runtime_error on a
// message that does not fit the grid.
MergedResult merge_result_message(const std::vector<std::byte>& bytes, const TileGrid& grid, Film& film);

std::vector<std::byte> text_bytes(const std::string& text);
std::string bytes_text(const std::vector<std::byte>& bytes);

}  // namespace pivol
