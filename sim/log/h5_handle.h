#pragma once
// RAII ownership of HDF5 identifiers, and the few HDF5 helpers both the writer and reader use.
#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

namespace tumble::h5 {

class Handle {
public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

private:
  hid_t id_ = H5I_INVALID_HID;
};

// Turns off HDF5's own error printing (once per process): we report one line of our own.
void silence_errors();

// Throws std::runtime_error(what) when id < 0; returns id wrapped.
Handle check(hid_t id, const std::string& what);
void check_status(herr_t status, const std::string& what);

Handle string_type(std::size_t length);
void write_string_attr(hid_t obj, const char* name, const std::string& value);
void write_double_attr(hid_t obj, const char* name, double value);
void write_int_attr(hid_t obj, const char* name, long long value);
void write_int_array_attr(hid_t obj, const char* name, const std::vector<int>& values);
void write_string_array_attr(hid_t obj, const char* name, const std::vector<std::string>& values);
void write_string_dataset(hid_t loc, const char* name, const std::string& value);
void write_string_list_dataset(hid_t loc, const char* name, const std::vector<std::string>& values);

bool has_attr(hid_t obj, const char* name);
bool has_link(hid_t loc, const std::string& path);
std::string read_string_attr(hid_t obj, const char* name);
double read_double_attr(hid_t obj, const char* name);
long long read_int_attr(hid_t obj, const char* name);
std::string read_string_dataset(hid_t loc, const char* name);
std::vector<std::string> read_string_list_dataset(hid_t loc, const char* name);
std::vector<hsize_t> dims_of(hid_t dataset);

} // namespace tumble::h5
