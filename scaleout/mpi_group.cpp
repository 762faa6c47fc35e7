// The group of an MPI launch (compiled with MPI only; without it, start_mpi says how to build it).
#include "scaleout/group.hpp"

#include <cstdlib>

#ifdef AVIS_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#endif

namespace avis::scaleout {

#ifndef AVIS_HAVE_MPI

bool mpi_built() { return false; }

Result<std::unique_ptr<Group>> start_mpi(int&, char**&) {
    return Error{"", 0, "this avis was built without MPI: install libopenmpi-dev and configure with -DAVIS_MPI=ON"};
}

void abort_all(int code) { std::exit(code); }

#else

bool mpi_built() { return true; }

namespace {

constexpr int kRequest = 1, kResult = 2, kTask = 3, kGather = 4;
constexpr uint64_t kDone = ~uint64_t(0);
// Messages are sent in pieces of at most this many bytes (MPI counts are ints).
constexpr size_t kChunk = size_t(1) << 30;

void send_bytes(const std::string& s, int dest, int tag) {
    uint64_t n = s.size();
    MPI_Send(&n, 1, MPI_UINT64_T, dest, tag, MPI_COMM_WORLD);
    for (size_t at = 0; at < s.size(); at += kChunk)
        MPI_Send(s.data() + at, int(std::min(kChunk, s.size() - at)), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::string recv_bytes(int src, int tag) {
    uint64_t n = 0;
    MPI_Recv(&n, 1, MPI_UINT64_T, src, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string s(n, '\0');
    for (size_t at = 0; at < s.size(); at += kChunk)
        MPI_Recv(s.data() + at, int(std::min(kChunk, s.size() - at)), MPI_BYTE, src, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return s;
}

class Mpi final : public Group {
public:
    Mpi() {
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        MPI_Comm local;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
        MPI_Comm_size(local, &local_size_);
        MPI_Comm_free(&local);
    }
    ~Mpi() override { MPI_Finalize(); }

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    int local_size() const override { return local_size_; }

    void broadcast(std::string& bytes) override {
        uint64_t n = bytes.size();
        MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
        if (rank_ != 0) bytes.assign(n, '\0');
        for (size_t at = 0; at < n; at += kChunk)
            MPI_Bcast(bytes.data() + at, int(std::min<size_t>(kChunk, n - at)), MPI_BYTE, 0, MPI_COMM_WORLD);
    }

    std::vector<std::string> gather(const std::string& bytes) override {
        if (rank_ != 0) {
            send_bytes(bytes, 0, kGather);
            return {};
        }
        std::vector<std::string> all{bytes};
        for (int r = 1; r < size_; ++r) all.push_back(recv_bytes(r, kGather));
        return all;
    }

    void barrier() override { MPI_Barrier(MPI_COMM_WORLD); }

    Status run(size_t count, const Work& work, const Sink& sink, size_t& done_here) override {
        done_here = 0;
        Status st = rank_ == 0 ? serve(count, work, sink, done_here) : take(work, done_here);
        uint8_t failed = !st;
        MPI_Bcast(&failed, 1, MPI_UINT8_T, 0, MPI_COMM_WORLD);
        if (st && failed) return Error{"", 0, "stopped by an error on rank 0"};
        return st;
    }

private:
    // A worker: asks for a task, runs it, sends its result (which asks for the next), until told
    // there is none left.
    Status take(const Work& work, size_t& done_here) {
        MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
        std::optional<Error> first;
        for (;;) {
            uint64_t t = 0;
            MPI_Recv(&t, 1, MPI_UINT64_T, 0, kTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (t == kDone) break;
            auto r = work(size_t(t));
            ++done_here;
            // The result: the task, ok (1) or not (0), then the result or the error's message.
            std::string msg(9, '\0');
            std::memcpy(msg.data(), &t, 8);
            msg[8] = r ? 1 : 0;
            if (r) msg += *r;
            else {
                msg += r.error().what();
                if (!first) first = r.error();
            }
            send_bytes(msg, 0, kResult);
        }
        if (first) return *first;
        return Ok{};
    }

    // Rank 0: a thread hands out tasks and receives the results (MPI is called from that thread
    // only while it runs), this thread works on tasks too and calls the sink.
    Status serve(size_t count, const Work& work, const Sink& sink, size_t& done_here) {
        std::atomic<size_t> next{0};
        std::atomic<bool> stop{false};
        std::mutex m;
        std::condition_variable cv;
        struct Arrived {
            size_t task;
            bool ok;
            std::string bytes;
        };
        std::deque<Arrived> arrived;
        bool served = false;
        auto take_next = [&]() -> uint64_t {
            if (stop.load()) return kDone;
            const size_t t = next.fetch_add(1);
            return t < count ? uint64_t(t) : kDone;
        };
        std::thread comm([&] {
            int active = size_ - 1;
            while (active > 0) {
                int flag = 0;
                MPI_Status status;
                MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
                if (!flag) {  // poll gently: this machine's cores render
                    std::this_thread::sleep_for(std::chrono::microseconds(200));
                    continue;
                }
                const int src = status.MPI_SOURCE;
                if (status.MPI_TAG == kRequest) {
                    MPI_Recv(nullptr, 0, MPI_BYTE, src, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                } else if (status.MPI_TAG == kResult) {
                    std::string msg = recv_bytes(src, kResult);
                    uint64_t t = 0;
                    std::memcpy(&t, msg.data(), 8);
                    const bool ok = msg[8] == 1;
                    if (!ok) stop = true;
                    {
                        std::lock_guard<std::mutex> lock(m);
                        arrived.push_back({size_t(t), ok, msg.substr(9)});
                    }
                    cv.notify_one();
                } else {
                    continue;  // a gather or broadcast of a later phase: not ours
                }
                const uint64_t t = take_next();
                MPI_Send(&t, 1, MPI_UINT64_T, src, kTask, MPI_COMM_WORLD);
                if (t == kDone) --active;
            }
            {
                std::lock_guard<std::mutex> lock(m);
                served = true;
            }
            cv.notify_one();
        });
        std::optional<Error> first;
        auto consume = [&](Arrived& a) {
            if (first) return;
            if (!a.ok) {
                first = Error{"", 0, a.bytes};
                stop = true;
                return;
            }
            if (Status s = sink(a.task, a.bytes); !s) first = s.error(), stop = true;
        };
        auto drain = [&](bool wait) {
            std::unique_lock<std::mutex> lock(m);
            for (;;) {
                while (!arrived.empty()) {
                    Arrived a = std::move(arrived.front());
                    arrived.pop_front();
                    lock.unlock();
                    consume(a);
                    lock.lock();
                }
                if (!wait || served) return;
                cv.wait(lock, [&] { return served || !arrived.empty(); });
            }
        };
        for (;;) {
            drain(false);
            const uint64_t t = take_next();
            if (t == kDone) break;
            auto r = work(size_t(t));
            ++done_here;
            Arrived a{size_t(t), bool(r), r ? std::move(*r) : r.error().what()};
            if (!r && !first) {  // this rank's own error keeps its file and line
                first = r.error();
                stop = true;
            }
            consume(a);
        }
        drain(true);
        comm.join();
        drain(false);
        if (first) return *first;
        return Ok{};
    }

    int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace

Result<std::unique_ptr<Group>> start_mpi(int& argc, char**& argv) {
    int provided = 0;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided) != MPI_SUCCESS)
        return Error{"", 0, "MPI_Init_thread failed"};
    if (provided < MPI_THREAD_SERIALIZED) {
        MPI_Finalize();
        return Error{"", 0, "this MPI library does not support threads (MPI_THREAD_SERIALIZED), which rank 0's work queue needs"};
    }
    return std::unique_ptr<Group>(std::make_unique<Mpi>());
}

void abort_all(int code) {
    int init = 0;
    MPI_Initialized(&init);
    if (init) MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
}

#endif

}  // namespace avis::scaleout
