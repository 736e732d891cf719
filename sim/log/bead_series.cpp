#include "log/bead_series.h"

#include <algorithm>
#include <cmath>

#include "log/log_schema.h"

namespace tumble {

namespace ls = log_schema;
using h5::Handle;

namespace {

// The decimal digits of a float dataset's scale-offset filter, or -1 without one.
int scale_offset_digits(hid_t dataset) {
  Handle dcpl(H5Dget_create_plist(dataset));
  if (!dcpl.valid()) return -1;
  unsigned flags = 0;
  std::size_t elements = 8;
  unsigned values[8] = {};
  unsigned config = 0;
  if (H5Pget_filter_by_id2(dcpl, H5Z_FILTER_SCALEOFFSET, &flags, &elements, values, 0, nullptr, &config) < 0) return -1;
  return elements >= 2 && values[0] == H5Z_SO_FLOAT_DSCALE ? static_cast<int>(values[1]) : -1;
}

// One group's series as the file holds it, or nothing when it is none (no value of [frames][N]...).
bool describe(hid_t file, const std::string& run, const std::string& name, std::size_t walls, BeadSeries& s) {
  const std::string path = run + name + "/" + ls::value;
  if (!h5::has_link(file, run + name) || !h5::has_link(file, path)) return false;
  Handle d(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!d.valid()) return false;
  const auto dims = h5::dims_of(d);
  Handle type(H5Dget_type(d));
  s.name = name;
  s.counts = H5Tget_class(type) == H5T_INTEGER;
  s.shape = SeriesShape::scalar;
  if (dims.size() == 3) {
    Handle dcpl(H5Dget_create_plist(d));
    hsize_t chunk[3] = {0, 0, 0};
    const bool per_component = dcpl.valid() && H5Pget_chunk(dcpl, 3, chunk) == 3 && chunk[2] == 1;
    s.shape = dims[2] == 3 && (per_component || dims[2] != walls) ? SeriesShape::vector : SeriesShape::per_wall;
  }
  s.unit = h5::has_attr(d, "unit") ? h5::read_string_attr(d, "unit") : "";
  const int digits = s.counts ? -1 : scale_offset_digits(d);
  s.precision = digits >= 0 ? std::pow(10.0, -digits) : 0.0;
  return true;
}

} // namespace

std::vector<BeadSeries> list_bead_series(hid_t file, const std::string& run, std::size_t walls) {
  std::vector<std::string> names;
  Handle g(H5Gopen2(file, run.c_str(), H5P_DEFAULT));
  if (!g.valid()) return {};
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, nullptr,
              [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
                static_cast<std::vector<std::string>*>(out)->push_back(name);
                return 0;
              },
              &names);
  // Format 1.1's fields in the order it wrote them, then any other.
  static const char* const known[] = {ls::temperature, ls::velocity, ls::angular_velocity,
                                      ls::wall_contact_time, ls::wall_contact_episodes, ls::wall_heat_received};
  std::stable_sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& n) {
      const auto* at = std::find(std::begin(known), std::end(known), n);
      return static_cast<int>(at - std::begin(known));
    };
    return rank(a) < rank(b);
  });
  std::vector<BeadSeries> out;
  for (const auto& name : names) {
    if (name == ls::position || name == ls::box || name == ls::radius || name == ls::species) continue;
    BeadSeries s;
    if (describe(file, run, name, walls, s)) out.push_back(std::move(s));
  }
  return out;
}

std::size_t series_width(const BeadSeries& s, std::size_t walls) {
  return s.shape == SeriesShape::scalar ? 1 : s.shape == SeriesShape::vector ? 3 : walls;
}

std::vector<hsize_t> series_dims(const BeadSeries& s, hsize_t n, hsize_t walls) {
  if (s.shape == SeriesShape::scalar) return {n};
  return {n, s.shape == SeriesShape::vector ? hsize_t{3} : walls};
}

// A vector series is chunked per component (x, y and z apart compress better); a per-wall one whole.
std::vector<hsize_t> series_chunk(const BeadSeries& s, hsize_t nc, hsize_t walls) {
  if (s.shape == SeriesShape::scalar) return {nc};
  return {nc, s.shape == SeriesShape::vector ? hsize_t{1} : walls};
}

} // namespace tumble
