// The MPI domain decomposition (parallel/mpi_domain.h). At a neighbour-list build: the contacts
// taken out of the list by log numbers, the sub-domains rebalanced if they drifted out of balance,
// the beads moved to their owners (Alltoallv: after a rebalance any rank may send to any), put in
// cell order, then the ghosts sent to the neighbour ranks and the contacts put back. Every other
// step: the ghosts' motion out and their sums back, to and from the neighbour ranks only.
// This file is long (about 710 lines) because it is the whole of what one rank does with the
// others, and each part packs and unpacks the same per-bead records: the reductions and gathers,
// the frames' exchange to bead-id slabs, the cuts and their neighbour ranks, migration, ghosts, the per-step exchanges, the checkpoint
// state and the session; the cuts themselves are parallel/bisection.*.
#include "parallel/mpi_domain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/simulation.h"

namespace tumble {

namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI failed in ") + what);
}

void put(std::vector<double>& b, const Vec3& v) { b.insert(b.end(), {v.x(), v.y(), v.z()}); }
Vec3 get3(const double*& p) {
  const Vec3 v(p[0], p[1], p[2]);
  p += 3;
  return v;
}

// A bead's index here by its log number: open addressing over twice as many slots as beads (a
// table sized by this rank's beads, never by the bed's).
class IndexOfId {
public:
  IndexOfId(const std::uint32_t* id, std::size_t n) {
    std::size_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    mask_ = slots - 1;
    key_.assign(slots, empty);
    value_.resize(slots);
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t s = slot_of(id[i]);
      while (key_[s] != empty && key_[s] != id[i]) s = (s + 1) & mask_;
      key_[s] = id[i], value_[s] = static_cast<std::uint32_t>(i);
    }
  }
  // The index of the bead with log number `id`, or -1.
  std::int64_t find(std::uint32_t id) const {
    for (std::size_t s = slot_of(id);; s = (s + 1) & mask_) {
      if (key_[s] == id) return value_[s];
      if (key_[s] == empty) return -1;
    }
  }

private:
  static constexpr std::uint32_t empty = 0xFFFFFFFFu; // no bead's log number (fewer than 2^32 beads)
  std::size_t slot_of(std::uint32_t id) const { return (static_cast<std::uint64_t>(id) * 0x9E3779B97F4A7C15ull >> 32) & mask_; }
  std::size_t mask_ = 0;
  std::vector<std::uint32_t> key_, value_;
};

// What travels, per bead, is the registry's (state/bead_fields.h): a migrating bead's `migrate`
// fields; a ghost at a build its `ghost_build` fields and its allowance; each step a ghost's
// `ghost_step` fields out and its `sums_back` fields (the rolling sum among them) back, added to
// the owner's. No field is packed by hand.
std::size_t ghost_record(const BeadState& p) {
  return bead_field::doubles_in(p, bead_field::ghost_build) + 1;
}
std::size_t motion_record(const BeadState& p) {
  return bead_field::doubles_in(p, bead_field::ghost_step);
}
std::size_t sums_record(const BeadState& p) {
  return bead_field::doubles_in(p, bead_field::sums_back);
}

} // namespace

MpiDomain::MpiDomain(MPI_Comm comm, double rebalance_threshold) : comm_(comm), threshold_(rebalance_threshold) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

// ---- reductions ---------------------------------------------------------------------------------

double MpiDomain::sum(double local) {
  double g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, comm_), "a sum");
  return g;
}
void MpiDomain::sum_in_place(double* values, int count) {
  check(MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, comm_), "a sum");
}
std::uint64_t MpiDomain::sum(std::uint64_t local) {
  std::uint64_t g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_UINT64_T, MPI_SUM, comm_), "a count");
  return g;
}
bool MpiDomain::any(bool local) {
  int l = local ? 1 : 0, g = 0;
  check(MPI_Allreduce(&l, &g, 1, MPI_INT, MPI_MAX, comm_), "a flag");
  return g != 0;
}
double MpiDomain::max(double local) {
  double g = 0;
  check(MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_MAX, comm_), "a maximum");
  return g;
}
void MpiDomain::two_largest(double& first, double& second) {
  std::vector<double> all(2 * static_cast<std::size_t>(size_));
  const double mine[2] = {first, second};
  check(MPI_Allgather(mine, 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, comm_), "the skin check");
  first = second = -HUGE_VAL;
  for (double e : all) {
    if (e > first) second = first, first = e;
    else if (e > second) second = e;
  }
}
void MpiDomain::barrier() {
  started_ = true;
  check(MPI_Barrier(comm_), "a barrier");
}

std::vector<std::string> MpiDomain::gather_bytes(const std::string& local) {
  std::vector<std::string> parts;
  if (rank_ == 0) parts.push_back(local);
  bool sent = false;
  pieces_to_rank0([&](std::string& piece) { return !sent && (piece = local, sent = true); },
                  [&](int, const std::string& piece) { parts.push_back(piece); });
  return parts;
}

// Each piece as its size + 1, then its bytes in chunks (a piece may pass the 2 GiB an int count
// can hold); a 0 ends a rank's pieces, so an empty piece arrives as one.
void MpiDomain::pieces_to_rank0(const std::function<bool(std::string&)>& next_piece,
                                const std::function<void(int, const std::string&)>& on_rank0) {
  auto chunks = [](std::uint64_t n, auto&& transfer) {
    for (std::uint64_t at = 0; at < n;) {
      const int chunk = static_cast<int>(std::min<std::uint64_t>(n - at, 1u << 30));
      transfer(at, chunk);
      at += static_cast<std::uint64_t>(chunk);
    }
  };
  if (rank_ == 0) {
    std::string piece;
    for (int r = 1; r < size_; ++r)
      for (;;) {
        std::uint64_t head = 0;
        check(MPI_Recv(&head, 1, MPI_UINT64_T, r, 7, comm_, MPI_STATUS_IGNORE), "gathering a checkpoint");
        if (head == 0) break;
        const std::uint64_t n = head - 1;
        piece.assign(n, '\0');
        chunks(n, [&](std::uint64_t at, int chunk) {
          check(MPI_Recv(piece.data() + at, chunk, MPI_BYTE, r, 8, comm_, MPI_STATUS_IGNORE), "gathering a checkpoint");
        });
        on_rank0(r, piece);
      }
    return;
  }
  std::string piece;
  for (;;) {
    piece.clear();
    const bool more = next_piece(piece);
    const std::uint64_t n = piece.size(), head = more ? n + 1 : 0;
    check(MPI_Send(&head, 1, MPI_UINT64_T, 0, 7, comm_), "sending a checkpoint");
    if (!more) break;
    chunks(n, [&](std::uint64_t at, int chunk) {
      check(MPI_Send(piece.data() + at, chunk, MPI_BYTE, 0, 8, comm_), "sending a checkpoint");
    });
  }
}

// Each rank's (id, value) records to rank 0, which places them one rank at a time: it holds the
// whole field and one rank's records, never every rank's at once.
void MpiDomain::gather_in_id_order(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field,
                                   std::size_t bytes_per_bead, std::vector<unsigned char>& out) {
  const std::size_t record = sizeof(std::uint32_t) + bytes_per_bead;
  const auto* f = static_cast<const unsigned char*>(field);
  const std::uint64_t total = sum(static_cast<std::uint64_t>(owned));
  out.clear();
  auto place = [&](const unsigned char* records, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) {
      std::uint32_t b = 0;
      std::memcpy(&b, records + k * record, sizeof b);
      if (b >= total) throw std::runtime_error("a gathered frame names bead " + std::to_string(b) + " of " + std::to_string(total));
      std::memcpy(&out[b * bytes_per_bead], records + k * record + sizeof b, bytes_per_bead);
    }
  };
  if (rank_ == 0) {
    out.assign(static_cast<std::size_t>(total) * bytes_per_bead, 0);
    for (std::size_t i = 0; i < owned; ++i) std::memcpy(&out[id[i] * bytes_per_bead], f + i * bytes_per_bead, bytes_per_bead);
  }
  bool sent = false;
  pieces_to_rank0(
      [&](std::string& piece) {
        if (sent) return false;
        piece.resize(owned * record);
        for (std::size_t i = 0; i < owned; ++i) {
          std::memcpy(&piece[i * record], &id[i], sizeof(std::uint32_t));
          std::memcpy(&piece[i * record + sizeof(std::uint32_t)], f + i * bytes_per_bead, bytes_per_bead);
        }
        return sent = true;
      },
      [&](int, const std::string& piece) {
        place(reinterpret_cast<const unsigned char*>(piece.data()), piece.size() / record);
      });
}

std::string MpiDomain::broadcast_bytes(const std::string& from_rank0) {
  std::uint64_t n = from_rank0.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_), "a broadcast");
  std::string out = rank_ == 0 ? from_rank0 : std::string(n, '\0');
  for (std::uint64_t at = 0; at < n;) {
    const int chunk = static_cast<int>(std::min<std::uint64_t>(n - at, 1u << 30));
    check(MPI_Bcast(out.data() + at, chunk, MPI_BYTE, 0, comm_), "a broadcast");
    at += static_cast<std::uint64_t>(chunk);
  }
  return out;
}

// (id, value) records, sorted by destination by counting, in one all-to-all (a record is one
// element of an MPI type, so an int count holds 2^31 beads a pair of ranks); each rank places
// what it receives in its slabs.
void MpiDomain::to_slabs(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field, std::size_t bytes_per_bead,
                         std::uint64_t slab_beads, std::uint64_t beads, std::vector<unsigned char>& out) {
  if (slab_beads == 0) throw std::invalid_argument("to_slabs: slabs of no beads");
  const std::size_t record = sizeof(std::uint32_t) + bytes_per_bead, ranks = static_cast<std::size_t>(size_);
  const auto* f = static_cast<const unsigned char*>(field);
  auto owner = [&](std::uint64_t b) { return static_cast<std::size_t>((b / slab_beads) % ranks); };
  std::vector<int> send_n(ranks, 0), recv_n(ranks, 0), send_at(ranks, 0), recv_at(ranks, 0);
  for (std::size_t i = 0; i < owned; ++i) ++send_n[owner(id[i])];
  check(MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm_), "a frame's slab counts");
  for (std::size_t r = 1; r < ranks; ++r) send_at[r] = send_at[r - 1] + send_n[r - 1], recv_at[r] = recv_at[r - 1] + recv_n[r - 1];
  std::vector<unsigned char> send(owned * record);
  std::vector<int> next(send_at);
  for (std::size_t i = 0; i < owned; ++i) {
    unsigned char* at = &send[static_cast<std::size_t>(next[owner(id[i])]++) * record];
    std::memcpy(at, &id[i], sizeof(std::uint32_t));
    std::memcpy(at + sizeof(std::uint32_t), f + i * bytes_per_bead, bytes_per_bead);
  }
  const std::size_t arriving = static_cast<std::size_t>(recv_at.back() + recv_n.back());
  std::vector<unsigned char> recv(arriving * record);
  MPI_Datatype rec;
  check(MPI_Type_contiguous(static_cast<int>(record), MPI_BYTE, &rec), "a frame's record type");
  check(MPI_Type_commit(&rec), "a frame's record type");
  const int sent = MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), rec, recv.data(), recv_n.data(), recv_at.data(), rec, comm_);
  MPI_Type_free(&rec);
  check(sent, "a frame's slabs");
  send = {};
  // This rank's slabs r, r + ranks, ...: all full but the bed's last.
  std::uint64_t mine = 0;
  for (std::uint64_t s = static_cast<std::uint64_t>(rank_); s * slab_beads < beads; s += ranks) mine += std::min(slab_beads, beads - s * slab_beads);
  if (arriving != mine)
    throw std::runtime_error("a frame's slabs: " + std::to_string(arriving) + " beads arrived for " + std::to_string(mine));
  out.assign(static_cast<std::size_t>(mine) * bytes_per_bead, 0);
  for (std::size_t k = 0; k < arriving; ++k) {
    std::uint32_t b = 0;
    std::memcpy(&b, &recv[k * record], sizeof b);
    if (b >= beads || owner(b) != static_cast<std::size_t>(rank_))
      throw std::runtime_error("a frame's slabs: bead " + std::to_string(b) + " arrived at the wrong rank");
    const std::uint64_t local = (b / slab_beads) / ranks * slab_beads + b % slab_beads;
    std::memcpy(&out[static_cast<std::size_t>(local) * bytes_per_bead], &recv[k * record + sizeof b], bytes_per_bead);
  }
}

// ---- the decomposition --------------------------------------------------------------------------

// New cuts from the owned beads' positions: all of them up to 2^17 beads in the bed, else every
// k-th bead by log number (the same sample on every rank; the cuts are then within a few per
// cent of the exact counts).
void MpiDomain::make_cuts(const BeadState& p, bool replicated) {
  const std::size_t owned = p.owned;
  std::vector<Vec3> sample;
  if (replicated) {
    sample.assign(p.position.begin(), p.position.begin() + static_cast<std::ptrdiff_t>(owned));
  } else {
    const std::uint64_t total = sum(static_cast<std::uint64_t>(owned));
    const std::uint64_t stride = std::max<std::uint64_t>(1, total >> 17);
    std::vector<double> mine;
    for (std::size_t i = 0; i < owned; ++i)
      if (p.id[i] % stride == 0) put(mine, p.position[i]);
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
    check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "the rebalance");
    int at = 0;
    for (int r = 0; r < size_; ++r) displs[r] = at, at += counts[r];
    std::vector<double> all(static_cast<std::size_t>(at));
    check(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm_),
          "the rebalance");
    for (std::size_t k = 0; k + 2 < all.size(); k += 3) sample.emplace_back(all[k], all[k + 1], all[k + 2]);
  }
  cuts_ = Bisection::of(std::move(sample), size_);
  find_neighbor_ranks();
}

std::vector<int> MpiDomain::cut_for(const std::vector<Vec3>& positions) {
  cuts_ = Bisection::of(positions, size_);
  std::vector<int> owner(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) owner[i] = cuts_.owner(positions[i]);
  return owner; // the neighbour ranks follow at the first redistribution, once the halo is known
}

void MpiDomain::find_neighbor_ranks() {
  neighbor_ranks_.clear();
  const Box mine = cuts_.box(rank_);
  for (int r = 0; r < size_; ++r)
    if (r != rank_ && cuts_.box(r).within(mine, halo_)) neighbor_ranks_.push_back(r);
}

void MpiDomain::redistribute(DomainBed& bed, bool replicated) {
  ++builds_;
  started_ = true;
  NeighborList& list = bed.pairs;
  BeadState& p = bed.beads;
  const std::size_t owned = p.owned;
  if (halo_ <= 0) { // 2 R_max + 2 a_max: the farthest pair the list can hold
    double r = 0;
    for (std::size_t i = 0; i < owned; ++i) r = std::max(r, p.radius[i]);
    halo_ = 2 * max(r) + 2 * list.max_allowance();
    if (!cuts_.empty()) find_neighbor_ranks(); // cuts made before the halo was known (cut_for)
  }
  // 1. The live contacts of the owned beads' rows, by log numbers, grouped by the owned bead of
  // the lower log number (each travels with it; an owned-ghost pair is listed only where that is
  // the owned bead): found in one pass over the list, then grouped by a counting sort, in the
  // list's order.
  carried_.clear();
  contact_start_.assign(owned + 1, 0);
  const std::size_t* const row_offset = list.offsets();
  const std::uint32_t* const partner = list.partners();
  const Vec3* const xi = list.tangential_overlaps();
  if (list.rows() == p.size()) {
    found_.clear();
    for (std::size_t i = 0; i < owned; ++i)
      for (std::size_t k = row_offset[i]; k < row_offset[i + 1]; ++k) {
        const Vec3& h = xi[k];
        if (h.isZero(0)) continue;
        const std::uint32_t j = partner[k], a = p.id[i], b = p.id[j];
        found_.push_back({a < b ? static_cast<std::uint32_t>(i) : j, {std::min(a, b), std::max(a, b), a < b ? h : Vec3(-h)}});
      }
    for (const auto& f : found_) ++contact_start_[f.bead + 1];
    for (std::size_t i = 0; i < owned; ++i) contact_start_[i + 1] += contact_start_[i];
    carried_.resize(contact_start_[owned]);
    std::vector<std::size_t> at(contact_start_.begin(), contact_start_.end() - 1);
    for (const auto& f : found_) carried_[at[f.bead]++] = f.contact;
  }
  // 2. Rebalance when the owned counts have drifted apart (and at the start).
  if (cuts_.empty() || replicated) { // the first cuts (a fresh start, or the bed split anew)
    make_cuts(bed.beads, replicated);
  } else {
    const double n = static_cast<double>(owned), most = max(n), mean = sum(n) / size_;
    if (mean > 0 && most / mean > threshold_)
      make_cuts(bed.beads, false), ++rebalances_;
  }
  // 3. The beads to their owners, in cell order; 4. the ghosts.
  migrate(bed, replicated);
  make_ghosts(bed);
  const double n = static_cast<double>(bed.beads.owned), most = max(n), mean = sum(n) / size_;
  imbalance_ = mean > 0 ? most / mean : 1.0;
}

// The carried contacts of the owned bead at index i (before migration: carried_ is grouped by it).
std::pair<std::vector<MpiDomain::Contact>::const_iterator, std::vector<MpiDomain::Contact>::const_iterator>
MpiDomain::contacts_of(std::size_t i) const {
  if (i + 1 >= contact_start_.size()) return {carried_.end(), carried_.end()};
  const auto begin = carried_.begin();
  return {begin + static_cast<std::ptrdiff_t>(contact_start_[i]), begin + static_cast<std::ptrdiff_t>(contact_start_[i + 1])};
}

// Moves each owned bead whose position is in another rank's box there, with its whole state and
// the contacts it carries. The arrivals are put after every bead here (owned and ghosts); then one
// permutation keeps the staying beads and the arrivals, in cell order. (At every build: the
// contact loop's windows of later beads (core/contact_loop.h) would otherwise grow to the end of
// the arrivals, and measured, the run was slower sorting only every contact.sort_interval_steps.)
void MpiDomain::migrate(DomainBed& bed, bool replicated) {
  BeadState& p = bed.beads;
  const std::size_t owned = p.owned;
  std::vector<int> dest(owned);
  for (std::size_t i = 0; i < owned; ++i) dest[i] = cuts_.owner(p.position[i]);
  std::vector<std::vector<double>> out(static_cast<std::size_t>(size_));
  if (!replicated)
    pack_leavers(p, dest, out);
  std::vector<std::uint32_t> keep;
  keep.reserve(owned);
  std::vector<Contact> staying; // the contacts the staying beads carry stay too
  for (std::size_t i = 0; i < owned; ++i)
    if (dest[i] == rank_) {
      keep.push_back(static_cast<std::uint32_t>(i));
      const auto [c0, c1] = contacts_of(i);
      staying.insert(staying.end(), c0, c1);
    }
  carried_.swap(staying);
  const std::size_t here = p.size();
  const std::size_t end = replicated ? here : unpack_arrivals(p, exchange_all(out), here);
  for (std::size_t i = here; i < end; ++i) keep.push_back(static_cast<std::uint32_t>(i));
  // Cell order; contacts are by log number, so nothing to renumber.
  std::vector<Vec3> kept_position(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) kept_position[k] = p.position[keep[k]];
  const std::vector<std::uint32_t> order = bed.pairs.spatial_order(kept_position);
  std::vector<std::uint32_t> sorted(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) sorted[k] = keep[order[k]];
  p.permute(sorted); // the leavers and the ghosts are dropped
  p.owned = keep.size();
}

// Packs each leaving bead for its rank: [the store's migrate fields (its wall ξ among them),
// contacts, (hi, ξ) per contact].
void MpiDomain::pack_leavers(const BeadState& p, const std::vector<int>& dest,
                             std::vector<std::vector<double>>& out) const {
  for (std::size_t i = 0; i < dest.size(); ++i) {
    if (dest[i] == rank_) continue;
    std::vector<double>& b = out[static_cast<std::size_t>(dest[i])];
    bead_field::pack(p, i, bead_field::migrate, b);
    const auto [c0, c1] = contacts_of(i);
    b.push_back(static_cast<double>(c1 - c0));
    for (auto c = c0; c != c1; ++c) b.push_back(double(c->hi)), put(b, c->tangential_overlap);
  }
}

// Every rank's packs to every rank (MPI_Alltoallv); what arrived here, in rank order.
std::vector<double> MpiDomain::exchange_all(const std::vector<std::vector<double>>& out) {
  std::vector<int> send_counts(static_cast<std::size_t>(size_)), recv_counts(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) send_counts[r] = static_cast<int>(out[r].size());
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_), "migration");
  std::vector<int> sd(static_cast<std::size_t>(size_)), rd(static_cast<std::size_t>(size_));
  int st = 0, rt = 0;
  for (int r = 0; r < size_; ++r) sd[r] = st, st += send_counts[r], rd[r] = rt, rt += recv_counts[r];
  std::vector<double> sendbuf(static_cast<std::size_t>(st)), recvbuf(static_cast<std::size_t>(rt));
  for (int r = 0; r < size_; ++r) std::copy(out[r].begin(), out[r].end(), sendbuf.begin() + sd[r]);
  migration_bytes_ += 8.0 * st;
  check(MPI_Alltoallv(sendbuf.data(), send_counts.data(), sd.data(), MPI_DOUBLE, recvbuf.data(), recv_counts.data(), rd.data(),
                      MPI_DOUBLE, comm_),
        "migration");
  return recvbuf;
}

// The arrived beads after the first n, with their contacts; the new count.
std::size_t MpiDomain::unpack_arrivals(BeadState& p, const std::vector<double>& arrived,
                                       std::size_t n) {
  // Counted first (a record: the fields, its contacts' count, then (hi, ξ) each), so that the
  // arrays grow once.
  const std::size_t fixed = bead_field::doubles_in(p, bead_field::migrate);
  std::size_t arrivals = 0;
  for (const double* q = arrived.data(); q < arrived.data() + arrived.size(); ++arrivals) {
    q += fixed;
    q += 1 + 4 * static_cast<std::size_t>(*q);
  }
  p.extend(n + arrivals);
  const double* q = arrived.data();
  const double* const end = q + arrived.size();
  while (q < end) {
    const std::size_t i = n++;
    ++beads_arrived_;
    bead_field::unpack(p, i, bead_field::migrate, q);
    const auto contacts = static_cast<std::size_t>(*q++);
    for (std::size_t c = 0; c < contacts; ++c) {
      const auto hi = static_cast<std::uint32_t>(*q++);
      carried_.push_back({p.id[i], hi, get3(q)});
      ++contacts_arrived_;
    }
  }
  return n;
}

// Sends each neighbour rank the owned beads within the halo of its box, appends theirs as
// ghosts, and puts the carried contacts back into the list (as local indices).
void MpiDomain::make_ghosts(DomainBed& bed) {
  BeadState& p = bed.beads;
  const std::size_t owned = p.owned;
  std::vector<double>& allowance = bed.owned_allowances(); // owned beads' first
  const std::size_t ranks = neighbor_ranks_.size();
  send_.assign(ranks, {});
  std::vector<Box> boxes;
  for (const int r : neighbor_ranks_) boxes.push_back(cuts_.box(r));
  const double halo2 = halo_ * halo_;
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t k = 0; k < ranks; ++k)
      if (boxes[k].distance2(p.position[i]) < halo2) send_[k].push_back(static_cast<std::uint32_t>(i));
  find_sum_receivers();
  out_.assign(ranks, {});
  for (std::size_t k = 0; k < ranks; ++k)
    for (const std::uint32_t i : send_[k]) {
      std::vector<double>& b = out_[k];
      bead_field::pack(p, i, bead_field::ghost_build, b);
      b.push_back(allowance.size() == owned ? allowance[i] : bed.pairs.base_allowance());
    }
  in_.assign(ranks, {});
  exchange(out_, in_);
  std::size_t n = owned;
  ghost_begin_.assign(ranks + 1, owned);
  const std::size_t record = ghost_record(p);
  for (std::size_t k = 0; k < ranks; ++k) n += in_[k].size() / record;
  if (allowance.size() != owned)
    allowance.assign(owned, bed.pairs.base_allowance());
  // Ghost slots (after the owned beads, which migrate() left alone): motion and mass terms from
  // the owner, the rest zero (never read for a ghost).
  p.extend(n);
  allowance.resize(n);
  std::size_t g = owned;
  for (std::size_t k = 0; k < ranks; ++k) {
    ghost_begin_[k] = g;
    const double* q = in_[k].data();
    for (std::size_t m = 0; m < in_[k].size() / record; ++m, ++g) {
      bead_field::unpack(p, g, bead_field::ghost_build, q);
      allowance[g] = *q++;
    }
  }
  ghost_begin_[ranks] = g;
  ghosts_ = n - owned;
  ghost_sum_ += ghosts_;
  carry_contacts(bed);
}

// The carried contacts into the list as local indices (owned beads and ghosts): each pair in
// the row of its lower index.
void MpiDomain::carry_contacts(DomainBed& bed) const {
  const BeadState& p = bed.beads;
  const std::size_t n = p.size();
  const IndexOfId local(p.id.data(), n);
  std::vector<NeighborList::Carried> contacts;
  contacts.reserve(carried_.size());
  for (const Contact& c : carried_) {
    const std::int64_t a = local.find(c.lo), b = local.find(c.hi);
    if (a < 0 || b < 0) continue; // its partner is out of reach: the pair cannot be touching
    const auto ua = static_cast<std::uint32_t>(a), ub = static_cast<std::uint32_t>(b);
    contacts.push_back({std::min(ua, ub), std::max(ua, ub), ua < ub ? c.tangential_overlap : Vec3(-c.tangential_overlap)});
  }
  bed.pairs.carry(n, std::move(contacts));
}

void MpiDomain::exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in,
                         const std::vector<std::size_t>* in_sizes) {
  const std::size_t ranks = neighbor_ranks_.size();
  std::vector<std::size_t> sizes(ranks);
  if (in_sizes) {
    sizes = *in_sizes;
  } else {
    std::vector<MPI_Request> requests;
    requests.reserve(2 * ranks);
    std::vector<std::uint64_t> out_size(ranks), in_size(ranks);
    for (std::size_t k = 0; k < ranks; ++k) {
      out_size[k] = out[k].size();
      requests.emplace_back();
      check(MPI_Irecv(&in_size[k], 1, MPI_UINT64_T, neighbor_ranks_[k], 11, comm_, &requests.back()), "the ghosts");
      requests.emplace_back();
      check(MPI_Isend(&out_size[k], 1, MPI_UINT64_T, neighbor_ranks_[k], 11, comm_, &requests.back()), "the ghosts");
    }
    check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "the ghosts");
    for (std::size_t k = 0; k < ranks; ++k) sizes[k] = static_cast<std::size_t>(in_size[k]);
  }
  post_exchange(out, in, sizes);
  wait_exchange();
}

void MpiDomain::post_exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in,
                              const std::vector<std::size_t>& in_sizes) {
  const std::size_t ranks = neighbor_ranks_.size();
  posted_.clear();
  posted_.reserve(2 * ranks);
  for (std::size_t k = 0; k < ranks; ++k) {
    in[k].resize(in_sizes[k]);
    posted_.emplace_back();
    check(MPI_Irecv(in[k].data(), static_cast<int>(in_sizes[k]), MPI_DOUBLE, neighbor_ranks_[k], 12, comm_, &posted_.back()),
          "the ghosts");
    posted_.emplace_back();
    check(MPI_Isend(out[k].data(), static_cast<int>(out[k].size()), MPI_DOUBLE, neighbor_ranks_[k], 12, comm_, &posted_.back()),
          "the ghosts");
    ghost_bytes_ += 8.0 * static_cast<double>(out[k].size());
  }
}

void MpiDomain::wait_exchange() {
  check(MPI_Waitall(static_cast<int>(posted_.size()), posted_.data(), MPI_STATUSES_IGNORE), "the ghosts");
  posted_.clear();
}

void MpiDomain::post_ghost_motion(BeadState& p) {
  const std::size_t ranks = neighbor_ranks_.size();
  out_.resize(ranks), in_.resize(ranks);
  const std::size_t motion = motion_record(p);
  for (std::size_t k = 0; k < ranks; ++k) {
    out_[k].resize(send_[k].size() * motion);
    double* w = out_[k].data();
    for (const std::uint32_t i : send_[k]) bead_field::pack_into(p, i, bead_field::ghost_step, w);
  }
  sizes_.resize(ranks);
  for (std::size_t k = 0; k < ranks; ++k) sizes_[k] = (ghost_begin_[k + 1] - ghost_begin_[k]) * motion;
  post_exchange(out_, in_, sizes_);
}

void MpiDomain::finish_ghost_motion(BeadState& p) {
  wait_exchange();
  const std::size_t ranks = neighbor_ranks_.size();
  const std::size_t motion = motion_record(p);
  ++ghost_steps_;
  for (std::size_t k = 0; k < ranks; ++k) {
    if (in_[k].size() != (ghost_begin_[k + 1] - ghost_begin_[k]) * motion)
      throw std::runtime_error("rank " + std::to_string(neighbor_ranks_[k]) + " sent the wrong number of ghosts");
    const double* q = in_[k].data();
    for (std::size_t g = ghost_begin_[k]; g < ghost_begin_[k + 1]; ++g) bead_field::unpack(p, g, bead_field::ghost_step, q);
  }
}

void MpiDomain::send_ghost_sums(BeadState& p) {
  const std::size_t ranks = neighbor_ranks_.size();
  out_.resize(ranks), in_.resize(ranks);
  const std::size_t sums = sums_record(p);
  for (std::size_t k = 0; k < ranks; ++k) {
    out_[k].resize((ghost_begin_[k + 1] - ghost_begin_[k]) * sums);
    double* w = out_[k].data();
    for (std::size_t g = ghost_begin_[k]; g < ghost_begin_[k + 1]; ++g)
      bead_field::pack_into(p, g, bead_field::sums_back, w);
  }
  sizes_.resize(ranks);
  for (std::size_t k = 0; k < ranks; ++k) sizes_[k] = send_[k].size() * sums;
  post_exchange(out_, in_, sizes_);
}

void MpiDomain::add_ghost_sums(BeadState& p) {
  wait_exchange();
  const std::size_t sums = sums_record(p);
  for (std::size_t k = 0; k < neighbor_ranks_.size(); ++k) {
    if (in_[k].size() != send_[k].size() * sums)
      throw std::runtime_error("rank " + std::to_string(neighbor_ranks_[k]) + " returned the wrong number of ghost sums");
    const double* q = in_[k].data();
    for (const std::uint32_t i : send_[k])
      bead_field::unpack_adding(p, i, bead_field::sums_back, q);
  }
}

void MpiDomain::find_sum_receivers() {
  receivers_.clear();
  for (const auto& s : send_) receivers_.insert(receivers_.end(), s.begin(), s.end());
  std::sort(receivers_.begin(), receivers_.end());
  receivers_.erase(std::unique(receivers_.begin(), receivers_.end()), receivers_.end());
}

// ---- checkpoints and the summary ---------------------------------------------------------------

std::vector<double> MpiDomain::state() const {
  std::vector<double> v{double(size_), double(rebalances_)};
  const auto cuts = cuts_.flat();
  v.insert(v.end(), cuts.begin(), cuts.end());
  v.push_back(double(neighbor_ranks_.size()));
  for (std::size_t k = 0; k < neighbor_ranks_.size(); ++k) {
    v.insert(v.end(), {double(neighbor_ranks_[k]), double(ghost_begin_[k]), double(ghost_begin_[k + 1]), double(send_[k].size())});
    for (const std::uint32_t i : send_[k]) v.push_back(double(i));
  }
  return v;
}

void MpiDomain::restore_state(const std::vector<double>& v, const BeadState& p) {
  std::size_t at = 0;
  auto next = [&] {
    if (at >= v.size()) throw std::runtime_error("the decomposition's saved state is cut short");
    return v[at++];
  };
  if (static_cast<int>(next()) != size_) throw std::runtime_error("the checkpoint's decomposition is for another rank count");
  rebalances_ = static_cast<std::size_t>(next());
  cuts_ = Bisection::from_flat(v, at);
  const auto ranks = static_cast<std::size_t>(next());
  neighbor_ranks_.assign(ranks, 0), send_.assign(ranks, {}),
      ghost_begin_.assign(ranks + 1, p.owned);
  for (std::size_t k = 0; k < ranks; ++k) {
    neighbor_ranks_[k] = static_cast<int>(next());
    ghost_begin_[k] = static_cast<std::size_t>(next());
    ghost_begin_[k + 1] = static_cast<std::size_t>(next());
    const auto count = static_cast<std::size_t>(next());
    for (std::size_t m = 0; m < count; ++m) send_[k].push_back(static_cast<std::uint32_t>(next()));
  }
  for (const auto& s : send_)
    for (const std::uint32_t i : s)
      if (i >= p.owned)
        throw std::runtime_error("the checkpoint's ghost lists name a bead this rank does not own");
  find_sum_receivers();
  if (ghost_begin_[ranks] != p.size())
    throw std::runtime_error("the checkpoint's ghosts do not match this rank's beads");
  ghosts_ = p.size() - p.owned;
}

std::string MpiDomain::summary() const {
  char buf[320];
  const double steps = static_cast<double>(std::max<std::size_t>(1, ghost_steps_ + builds_));
  std::snprintf(buf, sizeof buf,
                "decomposition: %d ranks by recursive coordinate bisection, %zu rebalance%s (threshold %.2f), owned beads "
                "max/mean %.3f at the last build; rank 0: %zu ghosts now, %.0f on average, %.3g kB sent per step for ghosts "
                "and %.3g kB per build for migration",
                size_, rebalances_, rebalances_ == 1 ? "" : "s", threshold_, imbalance_, ghosts_,
                builds_ ? static_cast<double>(ghost_sum_) / static_cast<double>(builds_) : 0.0, ghost_bytes_ / steps / 1e3,
                builds_ ? migration_bytes_ / static_cast<double>(builds_) / 1e3 : 0.0);
  return buf;
}

// ---- the session --------------------------------------------------------------------------------

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided); // only the main thread calls MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(int status) const {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();
}

} // namespace tumble
