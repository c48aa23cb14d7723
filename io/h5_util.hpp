#pragma once
// HDF5 plumbing shared by the io/ writers and readers (snapshots, checkpoints): an owning
// handle, the innermost error message and the exception that carries it, a guard that
// silences HDF5's own error printing, the (memory, file) type pair of each element type and
// scalar attributes. Included by io/*.cpp only, so hdf5.h never leaks into the headers
// other folders include.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace rockdem::h5 {

// The innermost message on HDF5's error stack: usually the concrete cause (errno text,
// "truncated file", "incorrect metadata checksum", ...) that the outer messages paraphrase.
std::string innermost_error();

// Owns one hid_t and closes it with the matching H5?close; closing on unwind keeps a
// failed write from leaking the file handle (which would block rewriting that file).
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  ~Handle() { close(); }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Close now and report the status (a destructor can only swallow it).
  herr_t close() {
    const hid_t id = std::exchange(id_, H5I_INVALID_HID);
    return id >= 0 && close_ ? close_(id) : 0;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// HDF5 prints its whole error stack to stderr by default, once per rank; our exceptions
// carry the message instead. Restores the previous handler so other code is unaffected.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Memory and (explicitly little-endian) file types for each element type we store.
template <class T>
std::pair<hid_t, hid_t> types() {
  if constexpr (std::is_same_v<T, double>)
    return {H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE};
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return {H5T_NATIVE_INT64, H5T_STD_I64LE};
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return {H5T_NATIVE_UINT64, H5T_STD_U64LE};
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return {H5T_NATIVE_INT32, H5T_STD_I32LE};
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return {H5T_NATIVE_UINT32, H5T_STD_U32LE};
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return {H5T_NATIVE_UINT8, H5T_STD_U8LE};
  else
    static_assert(!sizeof(T), "no HDF5 type for this element type");
}

// Throws std::runtime_error "<context>: <what> failed: <innermost HDF5 error>"; `context`
// names the file ("snapshot out/particles_00000100.h5").
[[noreturn]] void fail(std::string_view context, std::string_view what);

// Negative ids and statuses are HDF5's only failure signal.
inline hid_t check(hid_t id, std::string_view context, std::string_view what) {
  if (id < 0) fail(context, what);
  return id;
}

// A scalar attribute of `obj` (a file's root, a dataset). Collective in parallel HDF5:
// every rank writes the same value.
template <class T>
void write_attribute(hid_t obj, std::string_view context, const char* name, const T& value) {
  const std::string what = std::string("writing attribute ") + name;
  const auto [mem, disk] = types<T>();
  Handle space(check(H5Screate(H5S_SCALAR), context, what), H5Sclose);
  Handle a(check(H5Acreate2(obj, name, disk, space, H5P_DEFAULT, H5P_DEFAULT), context, what), H5Aclose);
  check(H5Awrite(a, mem, &value), context, what);
}
// A fixed-length, null-terminated string attribute.
void write_attribute(hid_t obj, std::string_view context, const char* name, const std::string& value);

}  // namespace rockdem::h5
