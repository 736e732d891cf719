#include "log/h5_handle.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace tumble::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
  case H5I_FILE: H5Fclose(id_); break;
  case H5I_GROUP: H5Gclose(id_); break;
  case H5I_DATASET: H5Dclose(id_); break;
  case H5I_DATASPACE: H5Sclose(id_); break;
  case H5I_DATATYPE: H5Tclose(id_); break;
  case H5I_ATTR: H5Aclose(id_); break;
  case H5I_GENPROP_LST: H5Pclose(id_); break;
  default: H5Idec_ref(id_); break;
  }
  id_ = H5I_INVALID_HID;
}

// HDF5's error stack (and its automatic printing) is per thread in a thread-safe build: every
// thread that calls HDF5 silences its own, once.
void silence_errors() {
  // No clean-up of HDF5's own at exit: every file we open is closed by its handle before then,
  // and after a failed write (a full disk) that clean-up retried the flush and crashed.
  static const bool no_atexit = H5dont_atexit() >= 0;
  (void)no_atexit;
  thread_local bool silenced = false;
  if (!silenced) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), silenced = true;
}

Handle check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error(what);
  return Handle(id);
}
void check_status(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
}

// Strings are fixed-length (null-terminated, UTF-8): variable-length ones live in HDF5's global
// heap, which has no checksum, and a corrupted one crashed HDF5 under the fuzzer. Fixed-length
// strings live in checksummed object headers (attributes) or in chunks with Fletcher-32.
Handle string_type(std::size_t length) {
  Handle t = check(H5Tcopy(H5T_C_S1), "string type");
  H5Tset_size(t, std::max<std::size_t>(1, length));
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

namespace {
void write_attr(hid_t obj, const char* name, hid_t type, hid_t space, const void* data) {
  Handle a = check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT),
                   std::string("create attribute ") + name);
  check_status(H5Awrite(a, type, data), std::string("write attribute ") + name);
}

// n strings packed at a fixed width (the longest plus its terminator).
std::pair<std::size_t, std::string> pack(const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  std::string buf(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) std::copy(values[i].begin(), values[i].end(), buf.begin() + i * width);
  return {width, buf};
}
} // namespace

void write_string_attr(hid_t obj, const char* name, const std::string& value) {
  Handle t = string_type(value.size() + 1);
  Handle s = check(H5Screate(H5S_SCALAR), "space");
  std::string buf = value;
  buf.push_back('\0');
  write_attr(obj, name, t, s, buf.data());
}
void write_double_attr(hid_t obj, const char* name, double value) {
  Handle s = check(H5Screate(H5S_SCALAR), "space");
  write_attr(obj, name, H5T_NATIVE_DOUBLE, s, &value);
}
void write_int_attr(hid_t obj, const char* name, long long value) {
  Handle s = check(H5Screate(H5S_SCALAR), "space");
  write_attr(obj, name, H5T_NATIVE_LLONG, s, &value);
}
void write_int_array_attr(hid_t obj, const char* name, const std::vector<int>& values) {
  hsize_t n = values.size();
  Handle s = check(H5Screate_simple(1, &n, nullptr), "space");
  write_attr(obj, name, H5T_NATIVE_INT, s, values.data());
}
void write_string_array_attr(hid_t obj, const char* name, const std::vector<std::string>& values) {
  auto [width, buf] = pack(values);
  hsize_t n = values.size();
  Handle t = string_type(width);
  Handle s = check(H5Screate_simple(1, &n, nullptr), "space");
  write_attr(obj, name, t, s, buf.data());
}
void write_string_dataset(hid_t loc, const char* name, const std::string& value) {
  write_string_list_dataset(loc, name, {value});
}
void write_string_list_dataset(hid_t loc, const char* name, const std::vector<std::string>& values) {
  auto [width, buf] = pack(values);
  hsize_t n = values.size(), maxn = H5S_UNLIMITED, chunk = std::max<hsize_t>(1, n);
  Handle t = string_type(width);
  Handle s = check(H5Screate_simple(1, &n, &maxn), "space");
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "dcpl");
  check_status(H5Pset_chunk(dcpl, 1, &chunk), "chunk");
  check_status(H5Pset_fletcher32(dcpl), "fletcher32");
  Handle d = check(H5Dcreate2(loc, name, t, s, H5P_DEFAULT, dcpl, H5P_DEFAULT), std::string("create ") + name);
  if (n > 0) check_status(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), std::string("write ") + name);
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

bool has_link(hid_t loc, const std::string& path) {
  // Check each component so that a missing parent is not an error.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (!part.empty() && part != "/" && H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

namespace {
constexpr std::size_t max_string_bytes = 64u << 20;

std::vector<std::string> unpack(const std::string& buf, std::size_t width, std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = buf.data() + i * width;
    out.emplace_back(p, strnlen(p, width));
  }
  return out;
}
} // namespace

std::string read_string_attr(hid_t obj, const char* name) {
  Handle a = check(H5Aopen(obj, name, H5P_DEFAULT), std::string("attribute ") + name + " missing");
  Handle ft = check(H5Aget_type(a), "type");
  if (H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) != 0)
    throw std::runtime_error(std::string("attribute ") + name + " is not a fixed-length string");
  Handle sp = check(H5Aget_space(a), "space");
  if (H5Sget_simple_extent_npoints(sp) != 1) throw std::runtime_error(std::string("attribute ") + name + " is not scalar");
  const std::size_t size = H5Tget_size(ft);
  if (size == 0 || size > max_string_bytes) throw std::runtime_error(std::string("attribute ") + name + " has a bad size");
  std::string buf(size, '\0');
  Handle t = string_type(size);
  check_status(H5Aread(a, t, buf.data()), std::string("read attribute ") + name);
  return unpack(buf, size, 1)[0];
}

double read_double_attr(hid_t obj, const char* name) {
  Handle a = check(H5Aopen(obj, name, H5P_DEFAULT), std::string("attribute ") + name + " missing");
  Handle sp = check(H5Aget_space(a), "space");
  Handle ft = check(H5Aget_type(a), "type");
  if (H5Sget_simple_extent_npoints(sp) != 1 ||
      (H5Tget_class(ft) != H5T_FLOAT && H5Tget_class(ft) != H5T_INTEGER))
    throw std::runtime_error(std::string("attribute ") + name + " is not a number");
  double v = 0;
  check_status(H5Aread(a, H5T_NATIVE_DOUBLE, &v), std::string("read attribute ") + name);
  return v;
}

long long read_int_attr(hid_t obj, const char* name) {
  Handle a = check(H5Aopen(obj, name, H5P_DEFAULT), std::string("attribute ") + name + " missing");
  Handle sp = check(H5Aget_space(a), "space");
  Handle ft = check(H5Aget_type(a), "type");
  if (H5Sget_simple_extent_npoints(sp) != 1 || H5Tget_class(ft) != H5T_INTEGER)
    throw std::runtime_error(std::string("attribute ") + name + " is not an integer");
  long long v = 0;
  check_status(H5Aread(a, H5T_NATIVE_LLONG, &v), std::string("read attribute ") + name);
  return v;
}

std::string read_string_dataset(hid_t loc, const char* name) {
  auto list = read_string_list_dataset(loc, name);
  if (list.size() != 1) throw std::runtime_error(std::string(name) + " is not one string");
  return list[0];
}

std::vector<std::string> read_string_list_dataset(hid_t loc, const char* name) {
  Handle d = check(H5Dopen2(loc, name, H5P_DEFAULT), std::string(name) + " missing");
  Handle ft = check(H5Dget_type(d), "type");
  if (H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) != 0)
    throw std::runtime_error(std::string(name) + " is not a list of fixed-length strings");
  Handle sp = check(H5Dget_space(d), "space");
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  const std::size_t width = H5Tget_size(ft);
  if (n < 0 || width == 0 || width > max_string_bytes ||
      static_cast<std::size_t>(n) * width > max_string_bytes)
    throw std::runtime_error(std::string(name) + " has a bad size");
  std::string buf(static_cast<std::size_t>(n) * width, '\0');
  Handle t = string_type(width);
  if (n > 0) check_status(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), std::string("read ") + name);
  return unpack(buf, width, static_cast<std::size_t>(n));
}

std::vector<hsize_t> dims_of(hid_t dataset) {
  Handle sp = check(H5Dget_space(dataset), "space");
  const int rank = H5Sget_simple_extent_ndims(sp);
  if (rank < 0 || rank > 8) throw std::runtime_error("bad rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  return dims;
}

} // namespace tumble::h5
