// Which job a render runs as: the one place that knows whether pivol was built with MPI.
#include "apps/render_job.h"

#include <cstdlib>

#include "apps/command_errors.h"
#include "core/base/error.h"
#ifdef PIVOL_MPI
#include "apps/mpi/mpi_render_job.h"
#endif

namespace pivol {

int launched_ranks() {
    for (const char* name : {"PMI_SIZE", "OMPI_COMM_WORLD_SIZE"})
        if (const char* value = std::getenv(name)) return std::atoi(value);
    return 1;
}

std::unique_ptr<RenderJob> make_render_job() {
    const int ranks = launched_ranks();
    if (ranks <= 1) return std::make_unique<RenderJob>();
#ifdef PIVOL_MPI
    return make_mpi_render_job();
#else
    throw InputError("", "",
                     "started as " + std::to_string(ranks) +
                         " processes by an MPI launcher, but this pivol was built without MPI (install "
                         "libmpich-dev and rebuild, or run it as one process)");
#endif
}

int run_as_job(const char* what, FunctionRef<int(RenderJob&)> command) {
    std::unique_ptr<RenderJob> job;
    if (int code = run_reporting_errors(what, [&] {
            job = make_render_job();
            return 0;
        }))
        return code;
    return job->exit_code(run_reporting_errors(what, [&] { return command(*job); }));
}

}  // namespace pivol
