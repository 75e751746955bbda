// Rank 0's side of a distributed pass. Runs of tiles go to whichever rank is free (dynamic:
// a slow tile delays only the rank that has it), and rank 0 renders runs itself on a render
// thread while its main thread hands out, merges and listens for the ranks' results.
#pragma once
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "apps/mpi/tile_messages.h"
#include "core/render/render_loop.h"

namespace pivol {

// The tiles of one pass still to hand out, taken by the ranks (and rank 0's render thread).
class TileQueue {
public:
    TileQueue(int tiles, int total_threads) : m_tiles(tiles), m_total_threads(total_threads) {}
    // The next run of tiles for a rank with `threads` threads; none once all are taken.
    Unit take(int threads, uint32_t target);

private:
    std::mutex m_mutex;
    int m_next = 0, m_tiles, m_total_threads;
};

class TileCoordinator {
public:
    // `threads`: each rank's thread count; `stop` is raised by an interrupt, or here when a rank
    // reports one (or fails), and stops every rank.
    TileCoordinator(std::vector<int> threads, const RenderOptions& options, Film& film, std::atomic<bool>& stop,
                    Messenger& messenger);
    // Returns once every tile of the pass is merged into the film, or, after a stop, once every
    // rank has sent what it had. Throws std::runtime_error naming the rank that failed.
    void run_pass(const PassTiles& pass);
    // Tells every rank that the render is over; no unit is out between passes.
    void finish();
    uint64_t units() const { return m_units; }

private:
    void hand_out(int rank, TileQueue& queue, uint32_t target);
    // One rank's answer to its unit; returns its failure, or "".
    std::string receive(const Message& message, const PassTiles& pass);

    std::vector<int> m_threads;
    TileGrid m_grid;
    Film& m_film;
    std::atomic<bool>& m_stop;
    Messenger& m_messenger;
    std::vector<bool> m_busy;  // per rank: a unit is out
    int m_busy_count = 0;
    uint64_t m_units = 0;
};

}  // namespace pivol
