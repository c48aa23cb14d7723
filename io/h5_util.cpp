#include "io/h5_util.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace rockdem::h5 {

std::string innermost_error() {
  std::string msg;
  auto take_first = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    if (e->desc) *static_cast<std::string*>(out) = e->desc;
    return 1;  // stop: the upward walk starts at the innermost entry
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_first, &msg);
  return msg;
}

void fail(std::string_view context, std::string_view what) {
  const std::string cause = innermost_error();
  throw std::runtime_error(fmt::format("{}: {} failed{}{}", context, what, cause.empty() ? "" : ": ", cause));
}

void write_attribute(hid_t obj, std::string_view context, const char* name, const std::string& value) {
  const std::string what = std::string("writing attribute ") + name;
  Handle type(check(H5Tcopy(H5T_C_S1), context, what), H5Tclose);
  check(H5Tset_size(type, value.size() + 1), context, what);  // C_S1 is null-terminated
  Handle space(check(H5Screate(H5S_SCALAR), context, what), H5Sclose);
  Handle a(check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), context, what), H5Aclose);
  check(H5Awrite(a, type, value.c_str()), context, what);
}

}  // namespace rockdem::h5
