// The side of a distributed render that every rank but 0 runs: render the units rank 0 hands
// out, send back their pixels, until rank 0 says the render is over.
#pragma once
#include <atomic>

#include "apps/mpi/tile_messages.h"
#include "apps/render_session.h"

namespace pivol {

// `stop` is this rank's interrupt flag: raised by a signal or by rank 0's stop message, it
// ends the unit in hand early (its result then says how far each pixel got).
void serve_tiles(const RenderSession& session, const RenderOptions& options, std::atomic<bool>& stop,
                 Messenger& messenger);

}  // namespace pivol
