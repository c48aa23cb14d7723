#include "io/h5_util.hpp"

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

}  // namespace rockdem::h5
