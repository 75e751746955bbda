// Handing out tiles, merging results, and stopping every rank together.
#include "apps/mpi/tile_coordinator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "apps/mpi/render_thread.h"
#include "core/base/parallel.h"

namespace pivol {

// Guided self-scheduling (Polychronopoulos and Kuck, 1987), weighted by threads: half this
// rank's share of what is left, so that runs shrink towards the end of the pass and the ranks
// finish together; at least a tile per thread, to keep its threads busy, and at most 8 per
// thread, so that the progress display and the time-budget pace see results often.
Unit TileQueue::take(int threads, uint32_t target) {
    std::lock_guard lock(m_mutex);
    const int left = m_tiles - m_next;
    const int share = int(std::ceil(0.5 * left * threads / m_total_threads));
    const int n = std::min(left, std::clamp(share, threads, 8 * threads));
    const Unit unit{m_next, m_next + n, target};
    m_next += n;
    return unit;
}

TileCoordinator::TileCoordinator(std::vector<int> threads, const RenderOptions& options, Film& film,
                                 std::atomic<bool>& stop, Messenger& messenger)
    : m_threads(std::move(threads)),
      m_grid(film.width(), film.height(), options.tile_size),
      m_film(film),
      m_stop(stop),
      m_messenger(messenger),
      m_busy(m_threads.size(), false) {}

void TileCoordinator::hand_out(int rank, TileQueue& queue, uint32_t target) {
    if (m_stop.load()) return;
    const Unit unit = queue.take(m_threads[rank], target);
    if (unit.tiles() == 0) return;
    // Rank 0's render thread writes only the tiles it took, so reading these is safe.
    m_messenger.send(rank, Tag::unit, unit_message(unit, m_grid, m_film));
    m_busy[rank] = true;
    ++m_busy_count;
    ++m_units;
}

std::string TileCoordinator::receive(const Message& message, const PassTiles& pass) {
    if (!m_busy[message.source]) return "rank " + std::to_string(message.source) + " answered a unit it was not given";
    m_busy[message.source] = false;
    --m_busy_count;
    if (message.tag == Tag::error) return "rank " + std::to_string(message.source) + ": " + bytes_text(message.bytes);
    if (message.tag != Tag::result)
        return "rank " + std::to_string(message.source) + " sent an unexpected message (tag " +
               std::to_string(int(message.tag)) + ")";
    const MergedResult merged = merge_result_message(message.bytes, m_grid, m_film);
    for (int i = 0; i < merged.unit.tiles(); ++i) pass.tile_done();
    // A rank that stopped short was interrupted (a signal that reached it alone): so is the job.
    if (!merged.complete) m_stop.store(true);
    return "";
}

void TileCoordinator::run_pass(const PassTiles& pass) {
    const int total_threads = std::accumulate(m_threads.begin(), m_threads.end(), 0);
    TileQueue queue(pass.count, total_threads);
    for (int rank = 1; rank < int(m_threads.size()); ++rank) hand_out(rank, queue, pass.target);
    RenderThread here([&] {
        for (Unit unit; !m_stop.load() && (unit = queue.take(m_threads[0], pass.target)).tiles() > 0;)
            parallel_for_index(unit.first_tile, unit.end_tile, [&](int tile) {
                pass.render(tile);
                pass.tile_done();
            });
    });
    std::string failure;
    bool stop_sent = false;
    while (m_busy_count > 0 || !here.finished()) {
        if (m_stop.load() && !stop_sent) {
            for (int rank = 1; rank < int(m_threads.size()); ++rank) m_messenger.send(rank, Tag::stop);
            stop_sent = true;
        }
        const std::optional<Message> message = m_messenger.poll();
        if (!message) {
            Messenger::nap();
            continue;
        }
        const std::string failed = receive(*message, pass);
        if (!failed.empty()) {
            failure = failed;
            m_stop.store(true);
        } else {
            hand_out(message->source, queue, pass.target);
        }
    }
    here.join();
    if (!failure.empty()) throw std::runtime_error(failure);
}

void TileCoordinator::finish() {
    for (int rank = 1; rank < int(m_threads.size()); ++rank) m_messenger.send(rank, Tag::done);
}

}  // namespace pivol
