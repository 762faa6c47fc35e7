// The processes a run is spread over: one (a plain run), or the ranks of an MPI launch
// (`mpirun -np K avis render ...`). What the avis command needs of them, and nothing of rendering:
// rank 0's bytes sent to every rank, a dynamic work queue whose results are gathered to rank 0,
// and a gather of one string per rank.
#pragma once

#include "core/error.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace avis::scaleout {

class Group {
public:
    virtual ~Group() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    // The ranks on this rank's machine (shared memory), this one included.
    virtual int local_size() const = 0;
    // Rank 0's `bytes` on every rank (collective).
    virtual void broadcast(std::string& bytes) = 0;
    // Rank 0 gets every rank's `bytes`, in rank order; the others get an empty list (collective).
    virtual std::vector<std::string> gather(const std::string& bytes) = 0;
    // A dynamic work queue (collective): tasks [0, count) go to the ranks as they ask for them
    // (rank 0 works too), `work(task)` runs on the rank that took it, and rank 0 calls
    // `sink(task, result)` for every result, on the thread that called run, in the order the
    // results arrive. The first error (a task's or the sink's) stops handing out tasks; run then
    // returns it on rank 0 (tasks already running finish first) and an error on the other ranks
    // too. `done_here` counts the tasks this rank ran.
    using Work = std::function<Result<std::string>(size_t task)>;
    using Sink = std::function<Status(size_t task, std::string& result)>;
    virtual Status run(size_t count, const Work& work, const Sink& sink, size_t& done_here) = 0;
    // A second before whose time the ranks wait for each other (collective).
    virtual void barrier() = 0;
};

// The group of a plain run: rank 0 of 1; run() calls work and sink in task order.
std::unique_ptr<Group> single_process();

// True when this build can run over MPI.
bool mpi_built();
// True when the environment says the process was started by an MPI launcher (mpirun, mpiexec,
// srun with PMI), with any number of ranks.
bool launched_by_mpi();
// MPI_Init (with threads: rank 0 serves the queue from a second thread) and the group of
// MPI_COMM_WORLD; MPI_Finalize when the group is destroyed. Error: a build without MPI.
Result<std::unique_ptr<Group>> start_mpi(int& argc, char**& argv);
// Ends every rank of the launch with `code` (MPI_Abort), after an error only this rank met.
[[noreturn]] void abort_all(int code);

}  // namespace avis::scaleout
