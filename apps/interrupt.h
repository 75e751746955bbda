// Ctrl-C and SIGTERM during a render: the handler only raises the stop request
// (core/base/stop_request.h); the render stops within the sample under way and the application
// saves what it has as a partial image.
#pragma once

namespace pivol {

void install_interrupt_handlers();

}  // namespace pivol
