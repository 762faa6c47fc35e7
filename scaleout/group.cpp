#include "scaleout/group.hpp"

#include <cstdlib>
#include <thread>

namespace avis::scaleout {

namespace {

class Single final : public Group {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    int local_size() const override { return 1; }
    void broadcast(std::string&) override {}
    std::vector<std::string> gather(const std::string& bytes) override { return {bytes}; }
    Status run(size_t count, const Work& work, const Sink& sink, size_t& done_here) override {
        done_here = 0;
        for (size_t t = 0; t < count; ++t) {
            auto r = work(t);
            ++done_here;
            if (!r) return r.error();
            if (Status s = sink(t, *r); !s) return s;
        }
        return Ok{};
    }
    void barrier() override {}
};

}  // namespace

std::unique_ptr<Group> single_process() { return std::make_unique<Single>(); }

bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
        if (std::getenv(v)) return true;
    return false;
}

}  // namespace avis::scaleout
