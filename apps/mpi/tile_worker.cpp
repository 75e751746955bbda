// A rank's loop: its main thread polls for rank 0's messages while a render thread renders
// the unit in hand into a film of the whole image (only that unit's pixels are used).
#include "apps/mpi/tile_worker.h"

#include <optional>
#include <stdexcept>

#include "apps/mpi/render_thread.h"

namespace pivol {

namespace {

class TileWorker {
public:
    TileWorker(const RenderSession& session, const RenderOptions& options, std::atomic<bool>& stop,
               Messenger& messenger)
        : m_session(session),
          m_options(options),
          m_stop(stop),
          m_messenger(messenger),
          m_film(session.scene().film.width, session.scene().film.height, session.scene().film.aovs),
          m_grid(m_film.width(), m_film.height(), options.tile_size) {}

    void run() {
        for (;;) {
            if (m_render && m_render->finished()) answer();
            const std::optional<Message> message = m_messenger.poll();
            if (!message) {
                Messenger::nap();
                continue;
            }
            if (message->tag == Tag::done) return;  // sent only when no unit is out
            if (message->tag == Tag::stop) m_stop.store(true);
            if (message->tag == Tag::unit) answer_later(message->bytes);
        }
    }

private:
    void answer_later(const std::vector<std::byte>& bytes) {
        try {
            m_unit = read_unit_message(bytes, m_grid, m_film);
        } catch (const std::exception& e) {
            m_messenger.send(0, Tag::error, text_bytes(e.what()));
            return;
        }
        m_render.emplace([this, unit = m_unit] {
            m_session.render_tiles(m_options, m_film, unit.first_tile, unit.end_tile, unit.target);
        });
    }

    // Exactly one answer per unit: its pixels, or why it failed.
    void answer() {
        try {
            m_render->join();
            m_messenger.send(0, Tag::result, result_message(m_unit, m_grid, m_film));
        } catch (const std::exception& e) {
            m_messenger.send(0, Tag::error, text_bytes(e.what()));
        }
        m_render.reset();
    }

    const RenderSession& m_session;
    const RenderOptions& m_options;
    std::atomic<bool>& m_stop;
    Messenger& m_messenger;
    Film m_film;
    TileGrid m_grid;
    Unit m_unit;
    std::optional<RenderThread> m_render;
};

}  // namespace

void serve_tiles(const RenderSession& session, const RenderOptions& options, std::atomic<bool>& stop,
                 Messenger& messenger) {
    TileWorker(session, options, stop, messenger).run();
}

}  // namespace pivol
