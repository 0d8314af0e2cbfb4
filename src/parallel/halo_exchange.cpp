#include "parallel/halo_exchange.hpp"

#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "base/resize_with_headroom.hpp"

namespace buoy {
namespace {

constexpr uint32_t kNoCell = 0xFFFFFFFFu;  // a particle outside the grid

void check(int status, const char* call) {
    if (status != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed");
}

// Seconds spent in `call`, added to `total`.
template <class Call>
void timed_wait(double& total, Call&& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

HaloExchange::HaloExchange(const MpiProcesses& processes, float support_radius,
                           const ExchangeOptions& options)
    : HaloExchange(processes.comm(), support_radius, options) {}

HaloExchange::HaloExchange(MPI_Comm comm, float support_radius, const ExchangeOptions& options)
    : comm_(comm), support_radius_(support_radius), options_(options), partition_(comm) {
    check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
    for (auto* v : {&send_bytes_, &receive_bytes_, &send_offsets_, &receive_offsets_})
        v->assign(size_t(size_), 0);
}

double HaloExchange::max_over_parts(double value) {
    double result = value;
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
    });
    return result;
}

bool HaloExchange::all_parts(bool value) {
    int mine = value ? 1 : 0, all = 0;
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
    });
    return all != 0;
}

double HaloExchange::sum_over_parts(double value) {
    // Gathered and summed in rank order on every process, not MPI_SUM, whose order MPI leaves
    // to the implementation.
    std::vector<double>& all = sum_terms_;
    all.resize(static_cast<size_t>(size_));
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allgather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_),
              "MPI_Allgather");
    });
    double sum = 0.0;
    for (const double v : all) sum += v;
    return sum;
}

void HaloExchange::sum_over_parts(ParticleFloats& values) {
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_FLOAT, MPI_SUM,
                            comm_),
              "MPI_Allreduce");
    });
}

void HaloExchange::gather_all(const std::vector<double>& mine, std::vector<double>& all) {
    const int count = int(mine.size());
    std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
    });
    int total = 0;
    for (int q = 0; q < size_; ++q) offsets[size_t(q)] = total, total += counts[size_t(q)];
    all.resize(size_t(total));
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(),
                             offsets.data(), MPI_DOUBLE, comm_),
              "MPI_Allgatherv");
    });
}

bool HaloExchange::owns(const GridGeometry& grid, float x, float y, float z) const {
    uint32_t key = 0;
    if (!grid.key_of(x, y, z, key)) return rank_ == 0;
    return partition_.owner(grid, key) == rank_;
}

// The cells of `fluid` and their particle counts: this process's own cells, or at the start
// (every process holding the whole world) a share of them, every size_-th cell.
void HaloExchange::balance(const GridGeometry& grid, const FluidState& fluid, bool whole_world) {
    std::vector<uint32_t> keys;
    keys.reserve(fluid.size());
    for (size_t i = 0; i < fluid.size(); ++i) {
        uint32_t key = 0;
        if (grid.key_of(fluid.x[i], fluid.y[i], fluid.z[i], key)) keys.push_back(key);
    }
    std::sort(keys.begin(), keys.end());
    std::vector<uint32_t> cells;
    ParticleFloats counts;
    for (size_t i = 0; i < keys.size();) {
        size_t j = i;
        while (j < keys.size() && keys[j] == keys[i]) ++j;
        if (!whole_world || long(keys[i]) % size_ == rank_) {
            cells.push_back(keys[i]);
            counts.push_back(float(j - i));
        }
        i = j;
    }
    timed_wait(stats_.seconds_waiting, [&] { partition_.balance(grid, cells, counts); });
}

// Whole cells go as ghosts, so that a ghost cell holds what it holds on a single process and
// the SIMD sums see the same runs of candidates: every cell within the neighbour runs of a
// cell within the neighbour runs of an owned cell (two cells across x and y, twice that of the
// thinner z-cells), its density then summed from all of its own neighbours. Two cells' points
// lie up to twice the jitter nearer than their centres.
glm::dvec3 HaloExchange::ghost_reach(const GridGeometry& grid) {
    const double widen = 2.0 * CellPartition::kJitterReach + 0.01;  // (and the points' rounding)
    return {(2.0 + widen) * double(grid.cell), (2.0 + widen) * double(grid.cell),
            (2.0 * double(grid.z_split) + widen) * double(grid.cell_z())};
}

void HaloExchange::held_box(const GridGeometry& grid, glm::dvec3& lo, glm::dvec3& hi) const {
    // A held particle's last cell has its point within the ghosts' reach of the region; the
    // particle lies within 0.7 of a cell of that point (kJitter), and has moved since by less
    // than the CFL bound lets a step move it: one more cell covers both.
    const PartBox& box = partition_.boxes().at(size_t(rank_));
    const glm::dvec3 widen = ghost_reach(grid) + glm::dvec3(1.5 * double(grid.cell));
    lo = box.lo - widen;
    hi = box.hi + widen;
}

double HaloExchange::bytes_held() const {
    auto held = [](const auto& v) { return double(v.capacity() * sizeof(v[0])); };
    double bytes = held(send_) + held(incoming_) + held(update_send_) + held(update_receive_);
    for (const ParticleFloats& a : staged_carried_) bytes += held(a);
    bytes += held(send_runs_) + held(send_run_parts_) + held(run_part_offsets_);
    for (const ThreadRuns& t : thread_runs_)
        bytes += held(t.runs) + held(t.parts) + held(t.destinations);
    for (const auto& list : ghosts_sent_) bytes += held(list);
    for (const auto& list : ghosts_received_) bytes += held(list);
    return bytes;
}

void HaloExchange::plan_ghost_updates(const GridGeometry& grid, const FluidState& fluid,
                                      const std::vector<uint8_t>& ghost) {
    ghosts_sent_.resize(size_t(size_));
    ghosts_received_.resize(size_t(size_));
    for (int q = 0; q < size_; ++q)
        ghosts_sent_[size_t(q)].clear(), ghosts_received_[size_t(q)].clear();
    const glm::dvec3 reach = ghost_reach(grid);
    std::vector<int>& destinations = destinations_;
    uint32_t cached_key = kNoCell;
    for (size_t i = 0; i < fluid.size(); ++i) {
        uint32_t key = 0;
        // Sorted: inside the grid (the re-sort removed the others).
        if (!grid.key_of(fluid.x[i], fluid.y[i], fluid.z[i], key))
            throw std::logic_error("HaloExchange: a sorted particle outside the grid");
        if (key != cached_key || i == 0) {
            cached_key = key;
            partition_.destinations(grid, key, reach, destinations);
        }
        if (i < ghost.size() && ghost[i]) {
            ghosts_received_[size_t(destinations[0])].push_back(uint32_t(i));
            continue;
        }
        // Owned here: to every other process that takes its cell as a ghost cell.
        for (size_t d = 1; d < destinations.size(); ++d)
            if (destinations[d] != rank_)
                ghosts_sent_[size_t(destinations[d])].push_back(uint32_t(i));
    }
    // Both sides must agree on every count, or the updates would mix particles up.
    update_send_counts_.assign(size_t(size_), 0);
    update_receive_counts_.assign(size_t(size_), 0);
    for (int q = 0; q < size_; ++q)
        update_send_counts_[size_t(q)] = int(ghosts_sent_[size_t(q)].size());
    std::vector<int>& told = update_send_offsets_;  // (scratch here)
    told.assign(size_t(size_), 0);
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Alltoall(update_send_counts_.data(), 1, MPI_INT, told.data(), 1, MPI_INT, comm_),
              "MPI_Alltoall");
    });
    for (int q = 0; q < size_; ++q)
        if (told[size_t(q)] != int(ghosts_received_[size_t(q)].size()))
            throw std::logic_error("HaloExchange: the ghosts here and their owner's list differ");
}

void HaloExchange::update_ghosts(std::initializer_list<float*> arrays) {
    const size_t k = arrays.size();
    for (auto* v : {&update_send_counts_, &update_receive_counts_, &update_send_offsets_,
                    &update_receive_offsets_})
        v->resize(size_t(size_));
    int sent = 0, received = 0;
    for (int q = 0; q < size_; ++q) {
        const size_t out = ghosts_sent_[size_t(q)].size(), in = ghosts_received_[size_t(q)].size();
        update_send_offsets_[size_t(q)] = sent, update_receive_offsets_[size_t(q)] = received;
        update_send_counts_[size_t(q)] = int(k * out),
        update_receive_counts_[size_t(q)] = int(k * in);
        sent += int(k * out), received += int(k * in);
    }
    update_send_.resize(size_t(sent));
    update_receive_.resize(size_t(received));
    size_t o = 0;
    for (int q = 0; q < size_; ++q)
        for (const uint32_t i : ghosts_sent_[size_t(q)])
            for (float* a : arrays) update_send_[o++] = a[i];
    stats_.bytes_sent += double(sent) * sizeof(float);
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Alltoallv(update_send_.data(), update_send_counts_.data(),
                            update_send_offsets_.data(), MPI_FLOAT, update_receive_.data(),
                            update_receive_counts_.data(), update_receive_offsets_.data(),
                            MPI_FLOAT, comm_),
              "MPI_Alltoallv");
    });
    o = 0;
    for (int q = 0; q < size_; ++q)
        for (const uint32_t i : ghosts_received_[size_t(q)])
            for (float* a : arrays) a[i] = update_receive_[o++];
}

bool HaloExchange::needs_rebalance(size_t owned) {
    if (++since_check_ < options_.rebalance_interval) return false;
    since_check_ = 0;
    const double mine = double(owned);
    double most = 0.0, total = 0.0;
    timed_wait(stats_.seconds_waiting, [&] {
        check(MPI_Allreduce(&mine, &most, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
        check(MPI_Allreduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
    });
    return most > options_.rebalance_imbalance * total / double(size_);
}

// The particles [begin, end) of `fluid`: keep[i] (0 leaves, 1 owned, 2 ghost) and, into
// `out` (cleared first), the runs of cells that go to other parts, with their parts.
void HaloExchange::classify(const GridGeometry& grid, const FluidState& fluid, glm::dvec3 reach,
                            bool first, size_t begin, size_t end, std::vector<uint8_t>& keep,
                            ThreadRuns& out) const {
    out.runs.clear();
    out.parts.clear();
    std::vector<int>& destinations = out.destinations;
    uint32_t cached_key = kNoCell;
    uint8_t keep_here = 0;
    bool sent = false;  // the run at hand goes elsewhere too
    for (size_t i = begin; i < end; ++i) {
        uint32_t key = 0;
        // Outside the grid: kept here, for the re-sort to remove and count.
        if (!grid.key_of(fluid.x[i], fluid.y[i], fluid.z[i], key)) key = kNoCell;
        if (key != cached_key || i == begin) {
            cached_key = key;
            if (key == kNoCell)
                destinations.assign(1, rank_);
            else
                partition_.destinations(grid, key, reach, destinations);
            keep_here = 0;
            sent = false;
            for (size_t d = 0; d < destinations.size(); ++d) {
                if (destinations[d] == rank_)
                    keep_here = d == 0 ? 1 : 2;
                else
                    sent = true;
            }
            // At the start every process holds the whole world: it keeps its own share.
            sent = sent && !first;
            // A run goes on into the next cell where that cell's particles go where its did.
            const bool goes_on =
                sent && !out.runs.empty() && out.runs.back().end == i &&
                std::equal(destinations.begin(), destinations.end(),
                           out.parts.begin() + out.runs.back().first_part,
                           out.parts.begin() + out.runs.back().first_part + out.runs.back().parts);
            if (sent && !goes_on) {
                out.runs.push_back({uint32_t(i), uint32_t(i), uint32_t(out.parts.size()),
                                    uint32_t(destinations.size())});
                out.parts.insert(out.parts.end(), destinations.begin(), destinations.end());
            }
        }
        keep[i] = keep_here;
        if (sent) out.runs.back().end = uint32_t(i + 1);
    }
}

void HaloExchange::exchange(const GridGeometry& grid, FluidState& fluid,
                            const std::vector<uint32_t>& last_cells, std::vector<uint8_t>& ghost,
                            const std::vector<ParticleFloats*>& carried, const Staging& staging) {
    if (carried.size() > kMaxCarried)
        throw std::logic_error("HaloExchange: more carried arrays than a record holds");
    // The first call: every process holds the whole world, and keeps its own share; or, from
    // parts (begin_from_parts), each holds its own particles, which go where they belong.
    const bool first = first_ && !from_parts_;
    const bool partition_now = first_;
    // The arrays that travel: those of the fluid's length. At the first call one may not be
    // made yet (nothing is sent then); after it every process has made each, so that all
    // agree on a record's length.
    std::vector<ParticleFloats*>& travels = travels_;
    travels.clear();
    // From parts, an array travels where every part with particles has made it (a part
    // without cannot tell), so that all agree on a record's length.
    uint32_t made_everywhere = ~0u;
    if (first_ && from_parts_) {
        uint32_t made_here = 0;
        for (size_t k = 0; k < carried.size(); ++k)
            if (fluid.size() == 0 || (carried[k]->size() == fluid.size())) made_here |= 1u << k;
        timed_wait(stats_.seconds_waiting, [&] {
            check(MPI_Allreduce(&made_here, &made_everywhere, 1, MPI_UINT32_T, MPI_BAND, comm_),
                  "MPI_Allreduce");
        });
    }
    for (size_t k = 0; k < carried.size(); ++k) {
        ParticleFloats* a = carried[k];
        if (a->size() == fluid.size() && (made_everywhere >> k & 1u))
            travels.push_back(a);
        else if (!first_)  // (after the first call every process has made each)
            throw std::logic_error(
                "HaloExchange: a carried array of another length than the "
                "fluid's");
    }
    const size_t k_travel = travels.size();
    if (!first) stride_ = sizeof(Record) + k_travel * sizeof(float);
    const size_t stride = stride_;
    first_ = false;
    if (partition_now) {
        balance(grid, fluid, !from_parts_);
        from_parts_ = false;
    } else if (needs_rebalance(fluid.size())) {
        balance(grid, fluid, false);
        ++stats_.rebalances;
    }
    ++stats_.exchanges;
    const glm::dvec3 reach = ghost_reach(grid);
    const size_t n = fluid.size();
    // Where a cell's particles go, worked out once for each run of particles in one cell (the
    // particles are sorted by cell, and move less than a cell a step): its owner, then the
    // parts that take it as a ghost. What stays here is only marked (keep: 1 owned, 2 ghost);
    // the runs that go elsewhere too are noted (send_runs_), and their records written
    // straight into the send buffer once its parts' lengths are known. On the world's threads,
    // each over a fixed share of the particles, their runs joined in order after.
    std::vector<uint8_t>& keep = *staging.marks;
    keep.resize(n);
    const long shares = std::max(1, omp_get_max_threads());
    if (thread_runs_.size() < size_t(shares)) thread_runs_.resize(size_t(shares));
#pragma omp parallel for schedule(static)
    for (long t = 0; t < shares; ++t)
        classify(grid, fluid, reach, first, n * size_t(t) / size_t(shares),
                 n * size_t(t + 1) / size_t(shares), keep, thread_runs_[size_t(t)]);
    send_runs_.clear();
    send_run_parts_.clear();
    for (long t = 0; t < shares; ++t) {
        const ThreadRuns& mine = thread_runs_[size_t(t)];
        const auto offset = uint32_t(send_run_parts_.size());
        for (SendRun run : mine.runs) {
            run.first_part += offset;
            send_runs_.push_back(run);
        }
        send_run_parts_.insert(send_run_parts_.end(), mine.parts.begin(), mine.parts.end());
    }
    std::fill(send_bytes_.begin(), send_bytes_.end(), 0);

    size_t total = 0;  // records received
    if (!first) {
        // Each part's records, in the order of this process's arrays.
        for (const SendRun& run : send_runs_)
            for (size_t d = 0; d < run.parts; ++d) {
                const int q = send_run_parts_[run.first_part + d];
                if (q == rank_) continue;
                send_bytes_[size_t(q)] += int((run.end - run.begin) * stride);
                if (d == 0) stats_.migrated += long(run.end - run.begin);
            }
        size_t bytes = 0;
        for (int q = 0; q < size_; ++q) {
            send_offsets_[size_t(q)] = int(bytes);
            bytes += size_t(send_bytes_[size_t(q)]);
            stats_.bytes_sent += double(send_bytes_[size_t(q)]);
        }
        resize_with_headroom(send_, bytes);
        // Each run's place in each part's records, then the records, on the world's threads.
        std::vector<size_t>& cursor = heads_;  // (scratch until the merge)
        cursor.assign(send_offsets_.begin(), send_offsets_.end());
        run_part_offsets_.resize(send_run_parts_.size());
        for (const SendRun& run : send_runs_)
            for (size_t d = 0; d < run.parts; ++d) {
                const int q = send_run_parts_[run.first_part + d];
                if (q == rank_) continue;
                run_part_offsets_[run.first_part + d] = cursor[size_t(q)];
                cursor[size_t(q)] += (run.end - run.begin) * stride;
            }
#pragma omp parallel for schedule(dynamic, 16)
        for (long r = 0; r < long(send_runs_.size()); ++r) {
            const SendRun& run = send_runs_[size_t(r)];
            for (size_t d = 0; d < run.parts; ++d) {
                if (send_run_parts_[run.first_part + d] == rank_) continue;
                unsigned char* at = &send_[run_part_offsets_[run.first_part + d]];
                for (size_t i = run.begin; i < run.end; ++i, at += stride) {
                    const Record rec{
                        fluid.x[i],  fluid.y[i],  fluid.z[i],  fluid.vx[i],
                        fluid.vy[i], fluid.vz[i], fluid.id[i], Record::pack(last_cells[i], d > 0)};
                    std::memcpy(at, &rec, sizeof rec);
                    for (size_t k = 0; k < k_travel; ++k)
                        std::memcpy(at + sizeof rec + k * sizeof(float), &(*travels[k])[i],
                                    sizeof(float));
                }
            }
        }
        timed_wait(stats_.seconds_waiting, [&] {
            check(MPI_Alltoall(send_bytes_.data(), 1, MPI_INT, receive_bytes_.data(), 1, MPI_INT,
                               comm_),
                  "MPI_Alltoall");
        });
        for (int q = 0; q < size_; ++q) {
            receive_offsets_[size_t(q)] = int(total);
            total += size_t(receive_bytes_[size_t(q)]);
        }
        incoming_.resize(total);
        timed_wait(stats_.seconds_waiting, [&] {
            check(MPI_Alltoallv(send_.data(), send_bytes_.data(), send_offsets_.data(), MPI_BYTE,
                                incoming_.data(), receive_bytes_.data(), receive_offsets_.data(),
                                MPI_BYTE, comm_),
                  "MPI_Alltoallv");
        });
        total /= stride;
    }

    // The particles kept here and those received, merged. Each sender's records come in the
    // order of the cells they were last sorted into, as do this process's own, and a cell's
    // particles all come from the one process that owned it: merging by that cell gives the
    // order a single process's arrays have before its re-sort. (At the start: the order the
    // particles were made in.)
    std::vector<size_t>& head = heads_;
    std::vector<size_t>& end = ends_;
    head.resize(static_cast<size_t>(size_));
    end.resize(static_cast<size_t>(size_));
    for (int q = 0; q < size_; ++q) {
        head[size_t(q)] = first ? 0 : size_t(receive_offsets_[size_t(q)]) / stride;
        end[size_t(q)] = first ? 0 : head[size_t(q)] + size_t(receive_bytes_[size_t(q)]) / stride;
    }
    // The merged arrays, written into the staging arrays and swapped into the fluid's.
    struct Out {
        ParticleFloats &x, &y, &z, &vx, &vy, &vz;
        std::vector<uint32_t>& id;
    } out{*staging.x, *staging.y, *staging.z, *staging.vx, *staging.vy, *staging.vz, *staging.id};
    const size_t kept = n - size_t(std::count(keep.begin(), keep.end(), uint8_t(0)));
    const size_t m = kept + total;
    for (auto* a : {&out.x, &out.y, &out.z, &out.vx, &out.vy, &out.vz}) resize_with_headroom(*a, m);
    resize_with_headroom(out.id, m);
    // Received record i, and its carried value k.
    auto record = [&](size_t i) {
        Record r;
        std::memcpy(&r, &incoming_[i * stride], sizeof r);
        return r;
    };
    auto carried_value = [&](size_t i, size_t k) {
        float v;
        std::memcpy(&v, &incoming_[i * stride + sizeof(Record) + k * sizeof(float)], sizeof v);
        return v;
    };
    for (size_t k = 0; k < k_travel; ++k) resize_with_headroom(staged_carried_[k], m);
    resize_with_headroom(ghost, m);
    long ghosts = 0;
    size_t local = 0;
    size_t o = 0;
    // The merge's order: by the cell a particle was last sorted into; a nozzle's particles,
    // not sorted yet, after all of those and in the order they were made (by id), as a single
    // process's arrays hold them.
    auto merge_key = [](uint32_t last_cell, uint32_t id) {
        return uint64_t(last_cell) << 32 | (last_cell == kNotSorted ? id : 0u);
    };
    auto received_key = [&](size_t i) {
        const Record r = record(i);
        return merge_key(r.last_cell(), r.id);
    };
    while (o < m) {
        int pick = -1;
        for (int q = 0; q < size_; ++q)
            if (head[size_t(q)] < end[size_t(q)] &&
                (pick < 0 || received_key(head[size_t(q)]) < received_key(head[size_t(pick)])))
                pick = q;
        // This process's own particles up to the next received one, in one run...
        const uint64_t next = pick < 0 ? 0 : received_key(head[size_t(pick)]);
        size_t run_end = local;
        if (first || pick < 0)
            run_end = n;
        else
            while (run_end < n && merge_key(last_cells[run_end], fluid.id[run_end]) < next)
                ++run_end;
        // ...copied a stretch of kept particles at a time.
        while (local < run_end) {
            if (keep[local] == 0) {
                ++local;
                continue;
            }
            size_t stretch_end = local + 1;
            while (stretch_end < run_end && keep[stretch_end] != 0) ++stretch_end;
            const auto from = ptrdiff_t(local), to = ptrdiff_t(stretch_end);
            for (auto [src, dst] : {std::pair{&fluid.x, &out.x},
                                    {&fluid.y, &out.y},
                                    {&fluid.z, &out.z},
                                    {&fluid.vx, &out.vx},
                                    {&fluid.vy, &out.vy},
                                    {&fluid.vz, &out.vz}})
                std::copy(src->begin() + from, src->begin() + to, dst->begin() + ptrdiff_t(o));
            std::copy(fluid.id.begin() + from, fluid.id.begin() + to,
                      out.id.begin() + ptrdiff_t(o));
            for (size_t k = 0; k < k_travel; ++k)
                std::copy(travels[k]->begin() + from, travels[k]->begin() + to,
                          staged_carried_[k].begin() + ptrdiff_t(o));
            for (size_t i = local; i < stretch_end; ++i, ++o) {
                ghost[o] = keep[i] == 2 ? 1 : 0;
                ghosts += ghost[o];
            }
            local = stretch_end;
        }
        if (pick < 0) break;
        const size_t received = head[size_t(pick)]++;
        const Record r = record(received);
        out.x[o] = r.x, out.y[o] = r.y, out.z[o] = r.z;
        out.vx[o] = r.vx, out.vy[o] = r.vy, out.vz[o] = r.vz;
        out.id[o] = r.id;
        for (size_t k = 0; k < k_travel; ++k) staged_carried_[k][o] = carried_value(received, k);
        ghost[o] = r.ghost() ? 1 : 0;
        ghosts += ghost[o];
        ++o;
    }
    std::swap(fluid.x, out.x), std::swap(fluid.y, out.y), std::swap(fluid.z, out.z);
    std::swap(fluid.vx, out.vx), std::swap(fluid.vy, out.vy), std::swap(fluid.vz, out.vz);
    std::swap(fluid.id, out.id);
    for (size_t k = 0; k < k_travel; ++k) std::swap(*travels[k], staged_carried_[k]);
    fluid.resize(m);  // the derived arrays
    stats_.ghosts = ghosts;
    stats_.ghosts_total += ghosts;
    if (partition_now && !first) {
        // From parts, most particles moved at once: the wire's buffers go back to what the
        // steps after need, a halo's worth.
        send_.clear(), send_.shrink_to_fit();
        incoming_.clear(), incoming_.shrink_to_fit();
    }
}

}  // namespace buoy
