// The MPI job: collective checks of each step, the hand-out of tiles (tile_coordinator.h,
// tile_worker.h), the counters of every rank summed on rank 0, and one exit code for all.
// A rank that dies aborts the job through MPICH's default error handler; since rank 0 writes
// its outputs only at the end, and then atomically, no output is replaced by a partial one.
#include "apps/mpi/mpi_render_job.h"

#include <mpi.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "apps/command_errors.h"
#include "apps/mpi/tile_coordinator.h"
#include "apps/mpi/tile_worker.h"
#include "core/base/stop_request.h"

namespace pivol {

namespace {

// RenderCounters is summed word by word.
constexpr int k_counter_words = int(sizeof(RenderCounters) / sizeof(uint64_t));
static_assert(sizeof(RenderCounters) == k_counter_words * sizeof(uint64_t), "RenderCounters holds only uint64_t");

class MpiRenderJob final : public RenderJob {
public:
    MpiRenderJob() {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("MPI does not support render threads");
        MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &m_ranks);
    }
    ~MpiRenderJob() override { MPI_Finalize(); }

    bool is_root() const override { return m_rank == 0; }
    int on_every_rank(const char* what, FunctionRef<void()> step) override;
    PassRunner pass_runner(const RenderOptions& options, Film& film, std::atomic<bool>& stop) override {
        m_coordinator = std::make_unique<TileCoordinator>(gather_threads(), options, film, stop, m_messenger);
        return [this](const PassTiles& pass) { m_coordinator->run_pass(pass); };
    }
    void serve(const RenderSession& session, const RenderOptions& options) override {
        gather_threads();
        serve_tiles(session, options, stop_request_flag(), m_messenger);
        sum_counters();
    }
    RenderCounters counters() override {
        end_render();
        return *m_counters;
    }
    std::string summary() const override;
    bool agree_on(bool value) override {
        int v = value;
        MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
        return v != 0;
    }
    // No collective here: mpiexec returns the failing status of any rank (rank 0's), and a rank
    // waiting in MPI_Finalize sleeps, where one waiting in MPICH's MPI_Bcast spins on a core.
    int exit_code(int code) override {
        end_render();
        return code;
    }

private:
    // Each rank's thread count, on rank 0 (the others get an empty vector).
    std::vector<int> gather_threads() {
        int mine = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
        std::vector<int> all(m_rank == 0 ? m_ranks : 0);
        MPI_Gather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        return all;
    }
    RenderCounters sum_counters() {
        const RenderCounters mine = total_counters();
        RenderCounters sum;
        MPI_Reduce(&mine, &sum, k_counter_words, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
        return sum;
    }
    // Rank 0, once the other ranks serve tiles: tells them the render is over, and sums the
    // counters. Every path after the render reaches it (counters(), or exit_code() after a
    // failure), so no rank is left waiting.
    void end_render() {
        if (!m_coordinator || m_counters) return;
        m_coordinator->finish();
        m_counters = sum_counters();
    }

    int m_rank = 0, m_ranks = 1;
    Messenger m_messenger;
    std::unique_ptr<TileCoordinator> m_coordinator;
    std::optional<RenderCounters> m_counters;
};

void send_text(const std::string& text, int rank) {
    MPI_Send(text.data(), int(text.size()), MPI_CHAR, rank, 0, MPI_COMM_WORLD);
}

std::string receive_text(int rank) {
    MPI_Status status;
    MPI_Probe(rank, 0, MPI_COMM_WORLD, &status);
    int size = 0;
    MPI_Get_count(&status, MPI_CHAR, &size);
    std::string text(size_t(size), '\0');
    MPI_Recv(text.data(), size, MPI_CHAR, rank, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return text;
}

// Rank 0 prints every failure once: its own as it would alone, another rank's with its number
// (all ranks failing alike on a bad scene make one message, not N).
int report_failures(const std::vector<int>& codes, const ErrorReport& own) {
    std::vector<std::string> printed;
    int code = 0;
    for (int rank = 0; rank < int(codes.size()); ++rank) {
        if (codes[rank] == 0) continue;
        code = std::max(code, codes[rank]);
        const std::string message = rank == 0 ? own.message : receive_text(rank);
        if (std::find(printed.begin(), printed.end(), message) != printed.end()) continue;
        printed.push_back(message);
        if (rank == 0)
            std::fprintf(stderr, "%s\n", message.c_str());
        else
            std::fprintf(stderr, "pivol: on rank %d of %zu: %s\n", rank, codes.size(),
                         message.substr(message.rfind("pivol: ", 0) == 0 ? 7 : 0).c_str());
    }
    return code;
}

int MpiRenderJob::on_every_rank(const char* what, FunctionRef<void()> step) {
    ErrorReport own{0, ""};
    try {
        step();
    } catch (...) {
        own = current_error_report(what);
    }
    std::vector<int> codes(m_rank == 0 ? m_ranks : 0);
    MPI_Gather(&own.exit_code, 1, MPI_INT, codes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (m_rank != 0 && own.exit_code != 0) send_text(own.message, 0);
    int code = m_rank == 0 ? report_failures(codes, own) : 0;
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return code;
}

std::string MpiRenderJob::summary() const {
    if (!m_coordinator) return "";
    char line[256];
    std::snprintf(line, sizeof line,
                  "MPI: %d ranks, %llu units handed out; rank 0 sent %llu messages (%.3g MB) and received %llu "
                  "(%.3g MB)",
                  m_ranks, (unsigned long long)m_coordinator->units(), (unsigned long long)m_messenger.messages_sent,
                  m_messenger.bytes_sent / 1e6, (unsigned long long)m_messenger.messages_received,
                  m_messenger.bytes_received / 1e6);
    return line;
}

}  // namespace

std::unique_ptr<RenderJob> make_mpi_render_job() { return std::make_unique<MpiRenderJob>(); }

}  // namespace pivol
