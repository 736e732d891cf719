#include "log/frame_chunks.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

#include "log/h5_handle.h"

namespace tumble {
using h5::check;
using h5::check_status;
using h5::Handle;

std::size_t FrameChunkLayout::beads_in(std::size_t slab) const {
  const std::uint64_t first = slab * slab_beads;
  return first >= beads ? 0 : static_cast<std::size_t>(std::min(slab_beads, beads - first));
}

std::size_t bead_width(const FrameChunkLayout::Dataset& d) { return d.inner.size() > 1 ? static_cast<std::size_t>(d.inner[1]) : 1; }
std::size_t chunks_per_slab(const FrameChunkLayout::Dataset& d) {
  return d.inner.size() > 1 && d.chunk.size() > 1 && d.chunk[1] ? static_cast<std::size_t>(d.inner[1] / d.chunk[1]) : 1;
}

// ---- bytes: a tag, N and the slab, then each group's datasets ----------------------------------

namespace {

constexpr char layout_tag[] = "tumble frame chunks 1";

void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void put_bytes(std::string& out, const std::string& b) { put_u64(out, b.size()), out += b; }

struct Cursor {
  const std::string& in;
  std::size_t at = 0;
  void need(std::size_t n) {
    if (n > in.size() - at) throw std::runtime_error("frame chunk layout: cut short");
  }
  std::uint64_t u64() {
    need(sizeof(std::uint64_t));
    std::uint64_t v;
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string bytes() {
    const std::uint64_t n = u64();
    need(n);
    std::string b = in.substr(at, n);
    at += n;
    return b;
  }
};

void put_group(std::string& out, const std::vector<FrameChunkLayout::Dataset>& g) {
  put_u64(out, g.size());
  for (const auto& d : g) {
    put_bytes(out, d.name);
    put_u64(out, d.counts);
    put_u64(out, d.inner.size());
    for (std::size_t i = 0; i < d.inner.size(); ++i) put_u64(out, d.inner[i]), put_u64(out, d.chunk[i]);
    put_bytes(out, d.type);
    put_bytes(out, d.creation);
  }
}

std::vector<FrameChunkLayout::Dataset> take_group(Cursor& c) {
  const std::uint64_t n = c.u64();
  if (n > 4096) throw std::runtime_error("frame chunk layout: too many datasets");
  std::vector<FrameChunkLayout::Dataset> g(n);
  for (auto& d : g) {
    d.name = c.bytes();
    d.counts = c.u64() != 0;
    const std::uint64_t rank = c.u64();
    if (rank < 1 || rank > 2) throw std::runtime_error("frame chunk layout: a dataset of rank " + std::to_string(rank + 1));
    for (std::uint64_t i = 0; i < rank; ++i) d.inner.push_back(c.u64()), d.chunk.push_back(c.u64());
    d.type = c.bytes();
    d.creation = c.bytes();
  }
  return g;
}

} // namespace

FrameChunkLayout::Dataset describe_frame_dataset(const std::string& name, std::int64_t dataset,
                                                 const std::vector<std::uint64_t>& inner) {
  FrameChunkLayout::Dataset d;
  d.name = name;
  Handle type = check(H5Dget_type(dataset), "type");
  Handle dcpl = check(H5Dget_create_plist(dataset), "dcpl");
  std::size_t n = 0;
  check_status(H5Tencode(type, nullptr, &n), "encode type");
  d.type.resize(n);
  check_status(H5Tencode(type, d.type.data(), &n), "encode type");
  n = 0;
  check_status(H5Pencode(dcpl, nullptr, &n), "encode dcpl");
  d.creation.resize(n);
  check_status(H5Pencode(dcpl, d.creation.data(), &n), "encode dcpl");
  std::vector<hsize_t> chunk(inner.size() + 1);
  if (H5Pget_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) != static_cast<int>(chunk.size()))
    throw std::runtime_error("a frame dataset is not chunked by frame");
  d.inner.assign(inner.begin(), inner.end());
  d.chunk.assign(chunk.begin() + 1, chunk.end());
  d.counts = H5Tget_class(type) == H5T_INTEGER;
  return d;
}

std::uint64_t common_slab_beads(const FrameChunkLayout& l) {
  if (l.run.empty() || l.run.front().chunk.empty()) return 0;
  const std::uint64_t slab = l.run.front().chunk.front();
  for (const auto* g : {&l.run, &l.settling})
    for (const auto& d : *g)
      if (d.chunk.empty() || d.chunk.front() != slab) return 0;
  return slab;
}

bool same_encoding(const FrameChunkLayout& a, const FrameChunkLayout& b) {
  auto same = [](const std::vector<FrameChunkLayout::Dataset>& x, const std::vector<FrameChunkLayout::Dataset>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].name != y[i].name || x[i].type != y[i].type || x[i].creation != y[i].creation || x[i].inner != y[i].inner ||
          x[i].chunk != y[i].chunk || x[i].counts != y[i].counts)
        return false;
    return true;
  };
  return a.beads == b.beads && a.slab_beads == b.slab_beads && same(a.run, b.run) && same(a.settling, b.settling);
}

std::uint32_t fletcher32(const unsigned char* data, std::size_t size) {
  std::uint32_t sum1 = 0, sum2 = 0;
  for (std::size_t words = size / 2; words > 0;) {
    const std::size_t run = std::min<std::size_t>(words, 360); // the most sums that cannot overflow
    words -= run;
    for (std::size_t k = 0; k < run; ++k, data += 2) {
      sum1 += (static_cast<std::uint32_t>(data[0]) << 8) | data[1];
      sum2 += sum1;
    }
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  if (size % 2) {
    sum1 += static_cast<std::uint32_t>(*data) << 8;
    sum2 += sum1;
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  sum1 = (sum1 & 0xffff) + (sum1 >> 16);
  sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  return (sum2 << 16) | sum1;
}

bool fletcher32_matches(const std::string& bytes) {
  if (bytes.size() < 4) return false;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size() - 4;
  const std::uint32_t stored = p[n] | (p[n + 1] << 8) | (p[n + 2] << 16) | (static_cast<std::uint32_t>(p[n + 3]) << 24);
  const std::uint32_t sum = fletcher32(p, n);
  const std::uint32_t swapped = ((sum & 0x00ff00ffu) << 8) | ((sum >> 8) & 0x00ff00ffu);
  return stored == sum || stored == swapped;
}

std::string FrameChunkLayout::to_bytes() const {
  std::string out(layout_tag, sizeof layout_tag);
  put_u64(out, beads);
  put_u64(out, slab_beads);
  put_group(out, run);
  put_group(out, settling);
  return out;
}

FrameChunkLayout FrameChunkLayout::from_bytes(const std::string& bytes) {
  if (bytes.compare(0, sizeof layout_tag, std::string(layout_tag, sizeof layout_tag)) != 0)
    throw std::runtime_error("frame chunk layout: not one");
  Cursor c{bytes, sizeof layout_tag};
  FrameChunkLayout l;
  l.beads = c.u64();
  l.slab_beads = c.u64();
  l.run = take_group(c);
  l.settling = take_group(c);
  if (c.at != bytes.size()) throw std::runtime_error("frame chunk layout: bytes past its end");
  if (l.slab_beads == 0 || l.slab_beads > l.beads) throw std::runtime_error("frame chunk layout: a slab of " + std::to_string(l.slab_beads) + " beads");
  return l;
}

// ---- the encoder: each dataset made again, one slab long, in a file held in memory ------------

struct ChunkEncoder::Impl {
  FrameChunkLayout layout;
  Handle file;
  std::vector<Handle> run, settling; // the layout's datasets, {1, slab, ...}
  std::vector<unsigned char> padded;  // an edge slab's values, zero past its beads

  Handle make(const FrameChunkLayout::Dataset& d, const std::string& name) {
    Handle type = check(H5Tdecode(d.type.data()), "frame chunks: decode a type");
    Handle dcpl = check(H5Pdecode(d.creation.data()), "frame chunks: decode a creation list");
    std::vector<hsize_t> dims{1, layout.slab_beads};
    if (d.inner.size() > 1) dims.push_back(d.inner[1]);
    Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "frame chunks: space");
    // No chunk cache: each write goes through the filters into the (memory) file at once.
    Handle dapl = check(H5Pcreate(H5P_DATASET_ACCESS), "frame chunks: dapl");
    check_status(H5Pset_chunk_cache(dapl, 0, 0, 1.0), "frame chunks: chunk cache");
    return check(H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, dcpl, dapl), "frame chunks: dataset " + name);
  }
};

ChunkEncoder::ChunkEncoder(const FrameChunkLayout& layout) : impl_(std::make_unique<Impl>()) {
  h5::silence_errors();
  Impl& m = *impl_;
  m.layout = layout;
  Handle fapl = check(H5Pcreate(H5P_FILE_ACCESS), "frame chunks: fapl");
  check_status(H5Pset_fapl_core(fapl, 1 << 20, 0), "frame chunks: core driver"); // no backing file
  check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "frame chunks: libver");
  // The name only tells HDF5's open files apart: nothing is made on disk.
  static std::atomic<unsigned> made{0};
  const std::string name = "tumble-frame-chunks-" + std::to_string(::getpid()) + "-" + std::to_string(made++);
  m.file = check(H5Fcreate(name.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl), "frame chunks: the memory file");
  for (std::size_t d = 0; d < layout.run.size(); ++d) m.run.push_back(m.make(layout.run[d], "run" + std::to_string(d)));
  for (std::size_t d = 0; d < layout.settling.size(); ++d) m.settling.push_back(m.make(layout.settling[d], "settling" + std::to_string(d)));
}

ChunkEncoder::ChunkEncoder(ChunkEncoder&&) noexcept = default;
ChunkEncoder& ChunkEncoder::operator=(ChunkEncoder&&) noexcept = default;
ChunkEncoder::~ChunkEncoder() = default;

EncodedChunk ChunkEncoder::encode(LogGroup g, std::size_t d, std::size_t part, const void* values, std::size_t count) {
  Impl& m = *impl_;
  const auto& datasets = g == LogGroup::run ? m.run : m.settling;
  const auto& info = m.layout.group(g);
  if (d >= datasets.size()) throw std::invalid_argument("frame chunks: no dataset " + std::to_string(d));
  const FrameChunkLayout::Dataset& ds = info[d];
  const std::size_t width = bead_width(ds), parts = chunks_per_slab(ds), slab = m.layout.slab_beads;
  if (part >= parts || count == 0 || count > slab) throw std::invalid_argument("frame chunks: chunk out of range");
  const std::size_t element = ds.counts ? sizeof(std::uint32_t) : sizeof(double);
  // An edge slab is written whole, zero past its beads, as the log's own edge chunk is filled; a
  // partial write would keep the last chunk's values there.
  if (count < slab) {
    m.padded.assign(slab * width * element, 0);
    std::memcpy(m.padded.data(), values, count * width * element);
    values = m.padded.data();
  }
  const hid_t mem_type = ds.counts ? H5T_NATIVE_UINT32 : H5T_NATIVE_DOUBLE;
  const std::size_t columns = width / parts; // of this chunk
  std::vector<hsize_t> mdims{slab, width}, mstart{0, part * columns}, mcount{slab, columns};
  std::vector<hsize_t> fstart{0, 0, part * columns}, fcount{1, slab, columns};
  if (ds.inner.size() == 1) mdims.pop_back(), mstart.pop_back(), mcount.pop_back(), fstart.pop_back(), fcount.pop_back();
  Handle mspace = check(H5Screate_simple(static_cast<int>(mdims.size()), mdims.data(), nullptr), "frame chunks: space");
  check_status(H5Sselect_hyperslab(mspace, H5S_SELECT_SET, mstart.data(), nullptr, mcount.data(), nullptr), "frame chunks: select");
  Handle fspace = check(H5Dget_space(datasets[d]), "frame chunks: space");
  check_status(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, fstart.data(), nullptr, fcount.data(), nullptr), "frame chunks: select");
  check_status(H5Dwrite(datasets[d], mem_type, mspace, fspace, H5P_DEFAULT, values), "frame chunks: filter a chunk");
  hsize_t size = 0;
  check_status(H5Dget_chunk_storage_size(datasets[d], fstart.data(), &size), "frame chunks: chunk size");
  EncodedChunk out;
  out.bytes.resize(size);
  check_status(H5Dread_chunk(datasets[d], H5P_DEFAULT, fstart.data(), &out.filter_mask, out.bytes.data()), "frame chunks: read a chunk");
  return out;
}

} // namespace tumble
