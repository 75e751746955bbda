// `pivol render` as an MPI job (mpiexec -n N): see apps/render_job.h for what each rank does.
#pragma once
#include <memory>

#include "apps/render_job.h"

namespace pivol {

// Initialises MPI (MPI_THREAD_FUNNELED: only each rank's main thread calls it); the job
// finalises it when destroyed.
std::unique_ptr<RenderJob> make_mpi_render_job();

}  // namespace pivol
