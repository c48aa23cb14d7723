#pragma once
// Template bodies of the field-table driven pack/unpack (included by particles.hpp).
#include <bit>

namespace rockdem {

template <class Pred>
void pack_particle(const ParticleStore& p, std::size_t i, Pred pred, std::vector<double>& out) {
  for (const FieldInfo& fi : field_table()) {
    if (!pred(fi)) continue;
    std::visit(
        [&](auto mem) {
          const auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          if constexpr (std::is_same_v<T, Vec3>) {
            out.push_back(arr[i].x());
            out.push_back(arr[i].y());
            out.push_back(arr[i].z());
          } else if constexpr (std::is_same_v<T, double>) {
            out.push_back(arr[i]);
          } else {
            out.push_back(std::bit_cast<double>(static_cast<std::int64_t>(arr[i])));
          }
        },
        fi.member);
  }
}

template <class Pred>
std::size_t unpack_particle(ParticleStore& p, std::size_t i, Pred pred, const double* in) {
  std::size_t k = 0;
  for (const FieldInfo& fi : field_table()) {
    if (!pred(fi)) continue;
    std::visit(
        [&](auto mem) {
          auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          if constexpr (std::is_same_v<T, Vec3>) {
            arr[i] = Vec3(in[k], in[k + 1], in[k + 2]);
            k += 3;
          } else if constexpr (std::is_same_v<T, double>) {
            arr[i] = in[k++];
          } else {
            arr[i] = static_cast<T>(std::bit_cast<std::int64_t>(in[k++]));
          }
        },
        fi.member);
  }
  return k;
}

template <class Pred>
std::size_t packed_size(Pred pred) {
  std::size_t n = 0;
  for (const FieldInfo& fi : field_table())
    if (pred(fi)) n += static_cast<std::size_t>(fi.components());
  return n;
}

}  // namespace rockdem
