// The processes one `pivol render` runs on: this one alone (the default, and the whole of a
// build without MPI), or the ranks of an MPI job (apps/mpi/, built with PIVOL_MPI), where
// rank 0 hands the tiles of each pass out, merges the pixels the other ranks render into its
// film, and alone writes outputs and prints anything but errors.
#pragma once
#include <memory>
#include <string>

#include "apps/render_session.h"
#include "core/base/function_ref.h"
#include "core/base/stats.h"

namespace pivol {

class RenderJob {
public:
    virtual ~RenderJob() = default;
    // The process that writes the outputs and prints; the others only render tiles.
    virtual bool is_root() const { return true; }
    // Runs `step` on every process. Alone its exceptions propagate; in a job every rank goes on
    // only if it succeeded on all of them, and otherwise rank 0 prints each failed rank's error
    // and every rank gets the exit code to return (nonzero). Returns 0 on success.
    virtual int on_every_rank(const char* /*what*/, FunctionRef<void()> step) {
        step();
        return 0;
    }
    // Rank 0: how each pass's tiles are shared with the other ranks (empty: all rendered here),
    // merging their pixels into `film`. Raises `stop` when a rank was interrupted.
    virtual PassRunner pass_runner(const RenderOptions& /*options*/, Film& /*film*/, std::atomic<bool>& /*stop*/) {
        return {};
    }
    // The other ranks: render the tiles rank 0 hands out until it says the render is over.
    virtual void serve(const RenderSession& /*session*/, const RenderOptions& /*options*/) {}
    // Rank 0, after the render: the counters of every process together.
    virtual RenderCounters counters() { return total_counters(); }
    // Rank 0: a line for the statistics on how the work was shared ("" alone).
    virtual std::string summary() const { return ""; }
    // Rank 0's `value`, on every rank: a decision only rank 0 can take (is the reference cached?).
    virtual bool agree_on(bool value) { return value; }
    // Called once the command is over on this process, with its exit code, which it returns.
    // Rank 0 first ends the other ranks' serving, if a failure left them at it.
    virtual int exit_code(int code) { return code; }
};

// The ranks an MPI launcher started this process among (1 when none did), from the environment
// it gives each one (MPICH's hydra and Slurm's PMI-2: PMI_SIZE; Open MPI: OMPI_COMM_WORLD_SIZE),
// read before MPI is touched so that a plain run never pays for initialising it.
int launched_ranks();

// This process alone, or the MPI job it is a rank of when mpiexec (or srun) started several.
// Throws InputError when several were started and this pivol was built without MPI.
std::unique_ptr<RenderJob> make_render_job();

// A subcommand run as this process's job: its exit code, with errors reported as
// run_reporting_errors does (under `what`).
int run_as_job(const char* what, FunctionRef<int(RenderJob&)> command);

}  // namespace pivol
